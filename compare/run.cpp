#include "compare/run.hpp"

#include "cfd_cases/models.hpp"
#include "compare/series.hpp"
#include "compare/writers.hpp"

namespace diefill::compare {

namespace {

CfdPhases phases_of(const Study& study, const std::string& model_name) {
  const cfd::Model& model = cfd::find_model(model_name);
  const cfd::ModelSetup setup = model.setup(study);
  CfdPhases phases;
  phases.powder_field = model.powder_field;
  phases.powder_density = setup.powder_density;
  // In the kinetic model the powder fraction packs to alpha_max, not 1.
  phases.packed_fraction = model_name == "kinetic" ? study.cfd.alpha_max : 1.0;
  return phases;
}

}  // namespace

CompareSummary run_compare(const Study& study, CompareOptions o) {
  const std::filesystem::path out = std::filesystem::path("out") / study.name;
  if (o.dem_dir.empty()) o.dem_dir = out / "dem";
  if (o.cfd_case.empty()) o.cfd_case = out / "cfd" / o.model;
  if (o.out_dir.empty()) o.out_dir = out / "compare" / o.model;

  const CfdPhases phases = phases_of(study, o.model);
  const DemFrame dem = read_dem_frame(o.dem_dir, o.time);
  const CfdResult cfd = read_openfoam_case(o.cfd_case, o.time);
  const GridFields fields = build_grid_fields(study, dem, cfd, phases);
  CompareSummary summary{compute_metrics(study, fields, dem, phases), dem.time, cfd.time, o.out_dir};
  Provenance provenance{study.name, study.text, o.model, dem.path, cfd.case_dir, dem.time, cfd.time};
  write_compare_outputs(o.out_dir, fields, summary.metrics, provenance);
  write_series(o.out_dir / "series.h5", study, o.dem_dir, o.cfd_case, phases, fields.grid, fields.inside);
  return summary;
}

}  // namespace diefill::compare
