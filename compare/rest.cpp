#include "compare/rest.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cfd_cases/powder_motion.hpp"

namespace diefill::compare {

namespace fs = std::filesystem;

namespace {

template <int dim>
double rms_speed(const dem::Particles<dim>& p) {
  double mv2 = 0.0, m = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    mv2 += p.mass[k] * p.velocity[k].squaredNorm();
    m += p.mass[k];
  }
  return m > 0.0 ? std::sqrt(mv2 / m) : 0.0;
}

}  // namespace

double dem_rms_speed(const DemFrame& frame) {
  return frame.dimension == 3 ? rms_speed(frame.particles_3d) : rms_speed(frame.particles);
}

MethodRest dem_rest(const fs::path& dem_dir, const DemFrame& frame, double rest_speed) {
  MethodRest r;
  r.threshold = rest_speed;
  r.rms_speed = dem_rms_speed(frame);
  std::ifstream in(dem_dir / "summary.json");
  if (!in) return r;
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (summary.is_discarded() || !summary.contains("end_reason") || !summary.contains("time")) return r;
  r.known = true;
  r.run_end = summary["end_reason"].get<std::string>();
  r.run_end_time = summary["time"].get<double>();
  // The last frame is written at the end of the run.
  const bool final_frame = std::abs(frame.time - r.run_end_time) <= 1e-9 * std::max(1.0, r.run_end_time);
  r.at_rest = final_frame && r.run_end == "equilibrium reached";
  return r;
}

MethodRest cfd_rest(const cfd::CaseInfo* info, double compared_time) {
  MethodRest r;
  // Not a case DieFill wrote, or the heavy gas: nothing known of a powder's rest.
  if (!info || !(info->start_mass > 0.0)) return r;
  const cfd::PowderMotion motion = cfd::read_powder_motion(info->dir);
  const cfd::RestState state = cfd::rest_state(*info, motion);
  if (!state.known) return r;
  r.known = true;
  r.threshold = state.threshold;
  r.run_end_time = state.time;
  r.run_end = state.stopped_at_rest ? "at rest" : "end time (cap)";
  // The speed recorded nearest the compared time.
  std::size_t nearest = 0;
  for (std::size_t k = 1; k < motion.time.size(); ++k) {
    if (std::abs(motion.time[k] - compared_time) < std::abs(motion.time[nearest] - compared_time)) nearest = k;
  }
  r.rms_speed = motion.rms_speed[nearest];
  r.at_rest = state.at_rest && compared_time >= state.time * (1.0 - 1e-9);
  return r;
}

}  // namespace diefill::compare
