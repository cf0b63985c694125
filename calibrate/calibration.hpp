#pragma once
// `diefill calibrate`: short DEM runs on a study's own powder that measure the
// material constants the continuum models take, so that no constant of a
// continuum is borrowed from another material (docs/calibration.md).
//
//   packing   the powder poured into a box and settled to the DEM's static
//             equilibrium; the solid fraction (2D: area, 3D: volume) of the
//             box's interior, three particle diameters clear of the walls, the
//             floor and the free surface. kinetic: alphaMax; interfoam: the
//             bulk density's packing.
//   repose    the same particles behind a gate on a rough platform (teeth the
//             bottom layer locks into) that ends in a drop; the gate vanishes once
//             the bed is at rest, the bed slumps, what runs past the edge falls
//             off; the angle of the flank left on the platform, fitted between
//             20 % and 80 % of the crest's height. kinetic: the internal friction
//             angle (for a cohesionless powder the angle of repose stands for it,
//             docs/calibration.md says how far).

#include <filesystem>
#include <optional>
#include <string>

#include "geometry/study.hpp"
#include "io/output_folder.hpp"

namespace diefill::calibrate {

struct PackingMeasurement {
  double solid_fraction = 0.0;
  int particles = 0;         // in the box
  geometry::Box interior;    // where the solid fraction was measured
  double settled_time = 0.0; // s of simulated time to the end criterion
  std::string end_reason;
};

struct ReposeMeasurement {
  double angle_degrees = 0.0;
  int flank_columns = 0;       // surface columns the flank's line was fitted to
  geometry::Vec2 flank_from = geometry::Vec2::Zero(), flank_to = geometry::Vec2::Zero();  // that line, first to last column
  double heap_height = 0.0;    // the deposit's crest above the platform's base, m
  int fell_off = 0;            // particles that ran past the platform's edge into the pit
  int particles = 0;
  double settled_time = 0.0;
  std::string end_reason;
};

struct Calibration {
  std::string fingerprint;  // of the inputs it was measured from (calibration_fingerprint)
  bool three_d = false;     // spheres (volume fractions) or disks (area fractions)
  PackingMeasurement packing;
  ReposeMeasurement repose;
};

struct CalibrationOptions {
  int threads = 1;
  bool quiet = false;
  // Where the settled particles of each run go (packing.csv, repose.csv: x, y[, z], r),
  // for plots; empty: not written.
  std::filesystem::path particles_dir;
  // The study's output folder, whose calibrate/ caches the calibration; empty: out/STUDY.
  std::filesystem::path study_dir;
};

// What the measurements depend on: the powder, its contact law and damping, the
// DEM's time step and end criteria, and the dimension. Another die or CFD
// setting does not change a calibration.
std::string calibration_fingerprint(const Study& study);

// The two runs' studies, derived from `study`: its powder and DEM settings in a
// box (packing), and that box's bed behind a gate that vanishes at `gate_time`
// on a long floor (repose). Exposed for tests and docs.
Study packing_study(const Study& study);
Study repose_study(const Study& study, double gate_time);

// Each measurement alone (a DEM run of some seconds; 3D, minutes).
PackingMeasurement measure_packing(const Study& study, const CalibrationOptions& options = {});
ReposeMeasurement measure_repose(const Study& study, double gate_time, const CalibrationOptions& options = {});

// Runs both measurements, the gate opening a tenth after the packing run's
// settling time. Throws std::runtime_error.
Calibration run_calibration(const Study& study, const CalibrationOptions& options = {});

// The Herschel-Bulkley yield stress that holds the calibration's heap at its
// measured slope at half its height: packing x solid density x g x (H / 2) x
// tan(angle of repose), Pa (docs/calibration.md says how far it stands for a powder).
double heap_yield_stress(const Calibration& c, double solid_density);

// The constants the study leaves unset, taken from the calibration, each with
// its source; those the study file sets stay as they are.
Study apply_calibration(Study study, const Calibration& calibration);

// STUDY_DIR/calibrate/calibration.json; STUDY_DIR empty: out/STUDY.
std::filesystem::path calibration_path(const Study& study, const std::filesystem::path& study_dir = {});
// The calibration's folder (the file's), held by this run while it measures and
// writes: two calibrations of one study would write one file.
io::OutputFolder hold_calibration_folder(const std::filesystem::path& file);
void write_calibration(const std::filesystem::path& file, const Calibration& calibration);
// The calibration in `file`, if there is one measured for this study's
// fingerprint; nullopt when missing or of other inputs. Throws on a damaged file.
std::optional<Calibration> read_calibration(const std::filesystem::path& file, const std::string& fingerprint);

// The cached calibration of the study, or a new one (run and written, with the
// settled particles beside it). `ran` says which.
Calibration calibration_for(const Study& study, const CalibrationOptions& options = {}, bool* ran = nullptr);

}  // namespace diefill::calibrate
