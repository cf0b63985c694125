// diefill compare STUDY: both results on one grid, metrics and fields.

#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "cli/commands.hpp"
#include "compare/run.hpp"

namespace diefill::cli {

namespace {

struct CompareCommandOptions {
  StudyOptions study;
  std::string model;
  double time = -1.0;
  std::string out;
  std::string dem_from;  // ENGINE:DIR: an engine's dumps as the DEM result
};

// "at rest (...)" or "still moving (...)", with how the run ended and the rms speed.
std::string describe(const compare::MethodRest& r) {
  const std::string speed = fmt::format("rms speed {:.3g} m/s", r.rms_speed);
  if (!r.known) return fmt::format("{}, how the run ended is not recorded", speed);
  return fmt::format("{} ({}; run ended: {} at {:.4g} s{})", r.at_rest ? "at rest" : "still moving", speed, r.run_end,
                     r.run_end_time, r.threshold > 0.0 ? fmt::format(", rest below {:.3g} m/s", r.threshold) : "");
}

// "0.21 (95 %: 0.15 to 0.28)", or "no measurable arching (...)" where the
// hydrostatic column lies in the interval.
std::string describe(const compare::JanssenFit& j) {
  if (j.points < 3) return fmt::format("not fitted ({} rows below the surface)", j.points);
  const std::string high = std::isfinite(j.k_mu_high) ? fmt::format("{:.3g}", j.k_mu_high) : "unbounded";
  if (!j.arching_measurable()) return fmt::format("no measurable arching (95 %: 0 to {})", high);
  return fmt::format("{:.3g} (95 %: {:.3g} to {})", j.k_mu, j.k_mu_low, high);
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto options = std::make_shared<CompareCommandOptions>();
  CLI::App* sub = app.add_subcommand("compare", "Put the DEM and CFD results of a study on one grid: fields and metrics");
  options->study.add_to(*sub);
  sub->add_option("--model", options->model, "CFD model to compare with (default: each of the study's cfd.models)");
  sub->add_option("--time", options->time, "Simulated time to compare, s (default: each method's final state)");
  sub->add_option("--out", options->out, "Output folder (default: out/STUDY/compare/MODEL)");
  sub->add_option("--dem-from", options->dem_from,
                  "ENGINE:DIR: the DEM result from the dumps of a deck `diefill export` wrote (ENGINE lammps or "
                  "liggghts, DIR its --out folder) instead of out/STUDY/dem");
  return {sub, [options] {
            const Study loaded = options->study.load();
            const std::vector<std::string> models = options->model.empty() ? loaded.cfd.models
                                                                           : std::vector<std::string>{options->model};
            const compare::DemSource dem =
                options->dem_from.empty() ? compare::DemSource{} : compare::parse_dem_from(options->dem_from);
            compare::check_source(dem, loaded);  // refused before a calibration runs
            const Study study = calibrated(loaded, false, models, /*needs_bulk_packing=*/true);
            for (const std::string& model : models) {
              compare::CompareOptions o;
              o.model = model;
              o.time = options->time;
              o.dem = dem;
              if (!options->out.empty()) o.out_dir = models.size() == 1 ? options->out : options->out + "/" + model;
              const compare::CompareSummary s = compare::run_compare(study, o);
              const auto& m = s.metrics;
              fmt::print("compare {} / {}: DEM{} t = {:.4g} s, CFD t = {:.4g} s\n", study.name, model,
                         dem.is_engine() ? " (" + dem.engine_title() + ")" : "", s.dem_time, s.cfd_time);
              fmt::print("  fill: empty share of the die DEM {:.3f}, CFD {:.3f}; overlap of the filled areas {:.3f}\n",
                         m.fill_shape.dem_empty_share, m.fill_shape.cfd_empty_share, m.fill_shape.overlap);
              fmt::print("  packed density ({} cells filled in both): DEM {:.5g}, CFD {:.5g} kg/m^3, CFD - DEM {:.3g} "
                         "+- {:.2g}\n", m.packed_density.cells, m.packed_density.dem_mean, m.packed_density.cfd_mean,
                         m.packed_density.bias, m.packed_density.bias_error);
              const compare::DensityVariation& v = m.density_variation;
              if (v.not_available.empty()) {
                fmt::print("  density variation ({} cells of {:.3g} m, depth trend removed): DEM cv {:.3g} +- {:.2g}, "
                           "CFD {:.3g} +- {:.2g}\n", v.cells, v.cell_size, v.dem_cv_detrended, v.dem_cv_error,
                           v.cfd_cv_detrended, v.cfd_cv_error);
              } else {
                fmt::print("  density variation: n/a ({})\n", v.not_available);
              }
              fmt::print("  Janssen K mu_w: DEM {}; CFD {}\n", describe(m.janssen_dem), describe(m.janssen_cfd));
              fmt::print("  state: DEM {}; CFD {}\n", describe(s.dem_rest), describe(s.cfd_rest));
              fmt::print("  output: {}\n", s.out_dir.string());
            }
            return 0;
          }};
}

}  // namespace diefill::cli
