#include "compare/run.hpp"

#include <fmt/format.h>

#include <optional>
#include <stdexcept>

#include "cfd_cases/case_writer.hpp"
#include "cfd_cases/models.hpp"
#include "compare/cfd_mass.hpp"
#include "compare/replicates.hpp"
#include "compare/series.hpp"
#include "compare/writers.hpp"
#include "geometry/study_file.hpp"
#include "io/output_folder.hpp"
#include "io/study_layout.hpp"

namespace diefill::compare {

namespace {

CfdPhases phases_of(const Study& study, const std::string& model_name) {
  const cfd::Model& model = cfd::find_model(model_name);
  const cfd::ModelSetup setup = model.setup(study);
  CfdPhases phases;
  phases.powder_field = model.powder_field;
  phases.powder_density = setup.powder_density;
  phases.packed_fraction = setup.packed_field_value;
  phases.solid_fraction_per_unit = setup.solid_fraction_per_unit;
  return phases;
}

// The frame's particles' mass. 2D: kg per metre of thickness (disks of unit thickness); 3D: kg.
double frame_mass(const DemFrame& frame) {
  double mass = 0.0;
  for (double m : frame.dimension == 3 ? frame.particles_3d.mass : frame.particles.mass) mass += m;
  return mass;
}

// diefill-case.json of the case, if DieFill wrote it.
std::optional<cfd::CaseInfo> case_info_if_written(const std::filesystem::path& case_dir) {
  try {
    return cfd::read_case_info(case_dir);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

CompareSummary run_compare(const Study& study, CompareOptions o) {
  const io::StudyLayout out(o.study_dir.empty() ? default_output_dir(study) : o.study_dir);
  if (o.dem.dir.empty()) o.dem.dir = out.dem();
  if (o.cfd_case.empty()) o.cfd_case = out.cfd_case(o.model);
  if (o.out_dir.empty()) o.out_dir = out.comparison(o.model);

  check_source(o.dem, study);  // an engine's dumps of another study are refused before the CFD is read
  const CfdPhases phases = phases_of(study, o.model);
  // At a time T: the CFD's written time nearest T, and the DEM frame nearest
  // that (not nearest T on its own), so the two states are as close in time as
  // the outputs allow. Without T: each method's final state.
  const CfdResult cfd = read_openfoam_case(o.cfd_case, o.time);
  // A time past what the case holds would silently be its last state.
  const double last = cfd.times.back(), first = cfd.times.front();
  if (o.time >= 0.0 && (o.time > last * (1.0 + 1e-9) + 1e-12 || o.time < first * (1.0 - 1e-9) - 1e-12)) {
    throw std::runtime_error(fmt::format("--time {:g}: the CFD case {} holds times {:g} to {:g} s only; give a time "
                                         "in that range, or none for each method's final state.",
                                         o.time, o.cfd_case.string(), first, last));
  }
  const DemFrame dem = read_source_frame(o.dem, study, o.time < 0.0 ? -1.0 : cfd.time);
  const GridFields fields = build_grid_fields(study, dem, cfd, phases);
  const std::optional<cfd::CaseInfo> info = case_info_if_written(o.cfd_case);
  // A 3D case stands only for a DEM with front and back walls, the 2D case for the others.
  const bool dem_walled_3d = dem.dimension == 3 && !(dem.period_z > 0.0);
  if (info && info->two_d == dem_walled_3d) {
    throw std::runtime_error(fmt::format(
        "{}: a {} CFD case, against a DEM run {} ({}): the two stand for different dies; write the case again "
        "(`diefill cfd`) for this study.", o.cfd_case.string(), info->two_d ? "2D" : "3D",
        dem.dimension == 2 ? "in 2D" : dem_walled_3d ? "in 3D with front and back walls" : "in 3D with a periodic depth",
        o.dem.dir.string()));
  }
  const MethodRest dem_state = source_rest(o.dem, dem, study.dem_rest_speed());
  const MethodRest cfd_state = cfd_rest(info ? &*info : nullptr, cfd.time);
  CompareSummary summary{compute_metrics(study, fields, dem, phases), dem.time, cfd.time, o.out_dir, dem_state, cfd_state};
  // The replicates, each at the frame the study's own run was compared at (DieFill's
  // runs only: an engine's export is one run).
  std::vector<unsigned> seeds{study.dem.seed};
  std::vector<Metrics> runs{summary.metrics};
  for (const ReplicateRun& replicate : o.dem.is_engine() ? std::vector<ReplicateRun>{} : dem_replicates(study, out)) {
    if (!std::filesystem::exists(replicate.dir)) {
      throw std::runtime_error(fmt::format("dem.replicates = {}: no DEM result in {} (seed {}); `diefill study` runs the "
                                           "replicates, or lower dem.replicates.", study.dem.replicates,
                                           replicate.dir.string(), replicate.seed));
    }
    const DemFrame frame = read_dem_frame(replicate.dir, o.time < 0.0 ? -1.0 : cfd.time);
    const Study replicate_study = with_seed(study, replicate.seed);
    runs.push_back(compute_metrics(replicate_study, build_grid_fields(replicate_study, frame, cfd, phases), frame, phases));
    seeds.push_back(replicate.seed);
  }
  summary.metrics.dem_replicates = replicate_spread(seeds, runs);
  Provenance provenance;
  provenance.study_name = study.name;
  provenance.study_text = study.text;
  provenance.model = o.model;
  provenance.dem_frame = dem.path;
  provenance.cfd_case = cfd.case_dir;
  provenance.dem_time = dem.time;
  provenance.cfd_time = cfd.time;
  provenance.dem_rest = dem_state;
  provenance.cfd_rest = cfd_state;
  provenance.dem_start_mass = frame_mass(read_source_frame(o.dem, study, 0.0));
  provenance.dem_source = o.dem.engine_title();
  provenance.dem_source_dir = o.dem.dir;
  provenance.dem_mass = frame_mass(dem);
  provenance.dem_mass_departed = dem.mass_departed;
  if (info && info->start_mass > 0.0) {
    // The mesh's own powder: at time 0 (after setFields) and at the compared time,
    // at the density and in the field the case was written with (a study
    // recalibrated or overridden since would weigh the case's alpha wrongly).
    const double depth = study.die.is_3d() ? study.die.depth : 1.0;
    CfdPhases written = phases;
    written.powder_field = info->powder_field;
    written.powder_density = info->powder_density;
    const CfdResult start = read_openfoam_case(o.cfd_case, 0.0);
    if (start.time != 0.0) {
      throw std::runtime_error(fmt::format("{}: no time 0 (the start fill setFields writes); the case's start mass "
                                           "cannot be measured. Run the case again (`diefill cfd`).",
                                           o.cfd_case.string()));
    }
    provenance.cfd_planned_start_mass = info->start_mass;
    provenance.cfd_start_mass = cfd_powder_mass(start, written, depth);
    provenance.cfd_mass = cfd_powder_mass(cfd, written, depth);
  }
  provenance.study_resolved = to_toml(study);
  // Held while the comparison is written: two compares into one folder would mix. Taken
  // only now, so a comparison refused above leaves no folder behind.
  const io::OutputFolder folder(o.out_dir, io::this_command(), [](const std::filesystem::path& dir) {
    return std::filesystem::exists(dir / "compare.h5") || std::filesystem::exists(dir / "metrics.json");
  });
  write_compare_outputs(o.out_dir, fields, summary.metrics, provenance);
  write_series(o.out_dir / "series.h5", study, o.dem, o.cfd_case, phases, fields.grid, fields.inside);
  return summary;
}

}  // namespace diefill::compare
