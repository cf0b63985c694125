#pragma once
// A parameter sweep's plan: the Cartesian product of each --set's values, one
// point a study with those overrides, every point loaded and checked before
// anything runs; and where each point stands (its done marker).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geometry/study_file.hpp"
#include "io/study_layout.hpp"

namespace diefill::pipeline {

// One --set: a key and its values (one value: a fixed override).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

struct SweepPoint {
  std::string id;                   // p000, p001, ...
  std::vector<std::string> values;  // one per axis
  std::vector<Override> overrides;  // every --set, in the order given
  std::string resolved;             // the resolved study (to_toml): the done marker's key
  std::filesystem::path dir;
};

// What a point's folder says of it.
enum class PointStatus {
  pending,     // never started
  unfinished,  // started, never ended (killed)
  failed,      // ended with an error
  stale,       // finished, for another version of the study or another mode
  done,
};
const char* to_string(PointStatus status);

enum class SweepMode { dem, study };  // `diefill dem` (--dem-only) or `diefill study` per point
const char* keyword(SweepMode mode);  // "dem", "study": the subcommand, and the done marker's mode

struct SweepPlan {
  std::filesystem::path study_file;  // absolute
  std::string name;                  // the study's name (of the first point)
  std::vector<SweepAxis> axes;
  std::vector<SweepPoint> points;
  io::SweepLayout layout{""};  // the sweep folder, absolute
  SweepMode mode = SweepMode::study;

  // The point's swept values, "key=value ..." (fixed overrides left out).
  std::string describe(const SweepPoint& point) const;
  // A point by its id (p003) or index (3); throws naming the range.
  const SweepPoint& point(const std::string& id_or_index) const;
  // Where the point's run writes: the point folder for `diefill dem` (dem/ in
  // it), out/STUDY/ inside it for `diefill study` (run from there).
  std::filesystem::path result_dir(const SweepPoint& point) const;
  PointStatus status(const SweepPoint& point) const;
  // points.csv: a row per point, its id and values.
  std::string points_csv() const;
};

// The values of one --set, split on commas outside brackets, braces and
// quotes: "0.1,0.2" is two values, "[1, 2],[3, 4]" two arrays. Throws on an
// empty value.
std::vector<std::string> split_sweep_values(const std::string& key, const std::string& list);

// The plan for `assignments` (each "KEY=V1,V2,..."), the first key varying
// slowest; `out` empty: io::default_sweep_dir. Throws std::runtime_error when
// no key has two values, a key is given twice, or any point is no valid study
// (naming the point), before anything is written.
SweepPlan plan_sweep(const std::filesystem::path& study_file, const std::vector<std::string>& assignments,
                     SweepMode mode, const std::filesystem::path& out = {});

// The point's overrides as {"key": "value", ...}, in the order given.
nlohmann::ordered_json overrides_json(const SweepPoint& point);

// A CSV field, quoted where it holds a comma, a quote or a newline.
std::string csv_field(const std::string& text);

}  // namespace diefill::pipeline
