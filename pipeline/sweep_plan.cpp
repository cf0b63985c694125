#include "pipeline/sweep_plan.hpp"

#include "pipeline/json_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace diefill::pipeline {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const char* to_string(PointStatus status) {
  switch (status) {
    case PointStatus::pending:
      return "pending";
    case PointStatus::unfinished:
      return "unfinished";
    case PointStatus::failed:
      return "failed";
    case PointStatus::stale:
      return "stale";
    case PointStatus::done:
      return "done";
  }
  __builtin_unreachable();
}

const char* keyword(SweepMode mode) {
  switch (mode) {
    case SweepMode::dem:
      return "dem";
    case SweepMode::study:
      return "study";
  }
  __builtin_unreachable();
}

std::vector<std::string> split_sweep_values(const std::string& key, const std::string& list) {
  std::vector<std::string> values;
  std::string current;
  int depth = 0;
  char quote = 0;
  auto push = [&] {
    const auto b = current.find_first_not_of(" \t");
    const auto e = current.find_last_not_of(" \t");
    if (b == std::string::npos) {
      throw std::runtime_error(
          fmt::format("--set {}={}: value {} of the list is empty; separate values by single commas, "
                      "as in --set {}=0.1,0.2.",
                      key, list, values.size() + 1, key));
    }
    values.push_back(current.substr(b, e - b + 1));
    current.clear();
  };
  for (const char c : list) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{' || c == '(') {
      ++depth;
    } else if (c == ']' || c == '}' || c == ')') {
      --depth;
    } else if (c == ',' && depth == 0) {
      push();
      continue;
    }
    current += c;
  }
  push();
  return values;
}

nlohmann::ordered_json overrides_json(const SweepPoint& point) {
  nlohmann::ordered_json o = nlohmann::ordered_json::object();
  for (const Override& kv : point.overrides) o[kv.key] = kv.value;
  return o;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string q = "\"";
  for (const char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string SweepPlan::describe(const SweepPoint& point) const {
  std::vector<std::string> parts;
  for (size_t k = 0; k < axes.size(); ++k) {
    if (axes[k].values.size() > 1) parts.push_back(axes[k].key + "=" + point.values[k]);
  }
  return fmt::format("{}", fmt::join(parts, " "));
}

const SweepPoint& SweepPlan::point(const std::string& which) const {
  for (const SweepPoint& p : points) {
    if (p.id == which) return p;
  }
  size_t index = 0;
  try {
    size_t used = 0;
    index = std::stoul(which, &used);
    if (used != which.size()) throw std::invalid_argument(which);
  } catch (const std::exception&) {
    index = points.size();
  }
  if (index >= points.size()) {
    throw std::runtime_error(fmt::format("--point {}: the sweep has points {} to {} (0 to {}).", which,
                                         points.front().id, points.back().id, points.size() - 1));
  }
  return points[index];
}

fs::path SweepPlan::result_dir(const SweepPoint& point) const {
  return mode == SweepMode::dem ? point.dir : point.dir / "out" / name;
}

PointStatus SweepPlan::status(const SweepPoint& point) const {
  const Json done = read_json_file(io::SweepLayout::point_done(point.dir));
  if (done.is_object()) {
    const bool same = done.value("mode", "") == keyword(mode) && done.value("study", "") == point.resolved;
    return same ? PointStatus::done : PointStatus::stale;
  }
  const Json attempt = read_json_file(io::SweepLayout::point_attempt(point.dir));
  if (!attempt.is_object()) return PointStatus::pending;
  return attempt.contains("exit") ? PointStatus::failed : PointStatus::unfinished;
}

std::string SweepPlan::points_csv() const {
  std::string csv = "point";
  for (const SweepAxis& a : axes) csv.append(",").append(csv_field(a.key));
  csv += "\n";
  for (const SweepPoint& p : points) {
    csv += p.id;
    for (const std::string& v : p.values) csv.append(",").append(csv_field(v));
    csv += "\n";
  }
  return csv;
}

SweepPlan plan_sweep(const fs::path& study_file, const std::vector<std::string>& assignments, SweepMode mode,
                     const fs::path& out) {
  SweepPlan s;
  s.study_file = fs::absolute(study_file);
  s.mode = mode;
  for (const std::string& a : assignments) {
    const Override kv = Override::parse(a);
    for (const SweepAxis& axis : s.axes) {
      if (axis.key == kv.key) {
        throw std::runtime_error(fmt::format(
            "--set {} is given twice; give all of its values in one list, as in --set {}=V1,V2.", kv.key, kv.key));
      }
    }
    s.axes.push_back({kv.key, split_sweep_values(kv.key, kv.value)});
  }
  size_t count = 1;
  bool swept = false;
  for (const SweepAxis& axis : s.axes) {
    count *= axis.values.size();
    swept = swept || axis.values.size() > 1;
  }
  if (!swept) {
    throw std::runtime_error(
        "a sweep needs at least one --set KEY=V1,V2,... with two or more values, as in "
        "diefill sweep STUDY --set powder.friction=0.1,0.2,0.3 (a single value is a fixed override).");
  }
  if (count > 100000) {
    throw std::runtime_error(fmt::format("the sweep has {} points; split it into sweeps of at most 100000.", count));
  }
  const int width = std::max<int>(3, static_cast<int>(std::to_string(count - 1).size()));
  for (size_t index = 0; index < count; ++index) {
    SweepPoint p;
    p.id = fmt::format("p{:0{}d}", index, width);
    size_t rest = index;
    p.values.resize(s.axes.size());
    for (size_t k = s.axes.size(); k-- > 0;) {  // the first key varies slowest
      p.values[k] = s.axes[k].values[rest % s.axes[k].values.size()];
      rest /= s.axes[k].values.size();
    }
    for (size_t k = 0; k < s.axes.size(); ++k) p.overrides.push_back({s.axes[k].key, p.values[k]});
    s.points.push_back(std::move(p));
  }
  // Every point loads through the same loader as `diefill check`, before anything runs.
  for (SweepPoint& p : s.points) {
    Study study;
    try {
      study = load_study(s.study_file, p.overrides);
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("point {} of the sweep ({}) is not a valid study, so nothing was run: {}",
                                           p.id, s.describe(p), e.what()));
    }
    if (s.name.empty()) s.name = study.name;
    p.resolved = to_toml(study);
  }
  s.layout = io::SweepLayout(fs::absolute(out.empty() ? io::default_sweep_dir(s.name) : out));
  for (SweepPoint& p : s.points) p.dir = s.layout.point(p.id);
  return s;
}

}  // namespace diefill::pipeline
