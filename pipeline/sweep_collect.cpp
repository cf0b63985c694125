#include "pipeline/json_file.hpp"
#include "pipeline/sweep_collect.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

namespace diefill::pipeline {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {


void add(MetricRow& row, const std::string& column, const std::string& value) {
  for (auto& [c, v] : row) {
    if (c == column) {
      v = value;
      return;
    }
  }
  row.emplace_back(column, value);
}

std::string number_text(const Json& v) {
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number_unsigned()) return std::to_string(v.get<unsigned long long>());
  return fmt::format("{}", v.get<double>());
}

// Numeric leaves of nested objects as prefix.a.b (arrays are left out: profiles,
// series), and with `booleans` the true/false leaves as `true` and `false`.
void flatten(MetricRow& row, const std::string& prefix, const Json& j, bool booleans = false) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(row, prefix + "." + k, v, booleans);
  } else if (j.is_number()) {
    add(row, prefix, number_text(j));
  } else if (booleans && j.is_boolean()) {
    add(row, prefix, j.get<bool>() ? "true" : "false");
  }
}

// Rows of a CSV with a header (lines starting with '#' skipped).
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& path) {
  std::vector<std::map<std::string, std::string>> rows;
  std::ifstream in(path);
  std::vector<std::string> header;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (size_t k = 0; k < cells.size() && k < header.size(); ++k) row[header[k]] = cells[k];
    rows.push_back(std::move(row));
  }
  return rows;
}

void dem_metrics(MetricRow& row, const fs::path& dem) {
  const Json summary = read_json_file(dem / "summary.json");
  if (summary.is_object()) {
    for (const auto& [k, v] : summary.items()) {
      if (v.is_number()) add(row, "dem." + k, number_text(v));
    }
    if (summary.contains("end_reason")) add(row, "dem.end_reason", summary.value("end_reason", ""));
    // A discharge's outlet width, steady rate, bulk density, steady and clogged (docs/discharge.md).
    if (summary.contains("discharge")) flatten(row, "dem.discharge", summary["discharge"], true);
  }
  for (const auto& r : read_csv(dem / "regions.csv")) {
    const auto name = r.find("region");
    if (name == r.end()) continue;
    for (const char* column : {"solid_fraction", "empty_fraction", "particles"}) {
      if (r.count(column)) add(row, "dem.region." + name->second + "." + column, r.at(column));
    }
  }
  // The final state in the measurement circles, averaged over them.
  const auto circles = read_csv(dem / "measurements.csv");
  if (!circles.empty()) {
    for (const char* column : {"solid_fraction", "coordination", "mean_pressure"}) {
      double sum = 0.0;
      int n = 0;
      for (const auto& c : circles) {
        if (!c.count(column)) continue;
        try {
          sum += std::stod(c.at(column));
          ++n;
        } catch (const std::exception&) {
        }
      }
      if (n) add(row, fmt::format("dem.{}_mean", column), fmt::format("{}", sum / n));
    }
    add(row, "dem.circles", std::to_string(circles.size()));
  }
}

}  // namespace

MetricRow point_metrics(const SweepPlan& s, const SweepPoint& p) {
  MetricRow row;
  const fs::path results = s.result_dir(p);
  dem_metrics(row, results / "dem");
  std::error_code ec;
  // compare/MODEL/metrics.json, and any other *metrics*.json a stage writes
  // (a feed-shoe study's fill ratio, for one), prefixed by their folder.
  std::vector<fs::path> files;
  if (fs::is_directory(results, ec)) {
    for (auto it = fs::recursive_directory_iterator(results, ec); it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      if (ec) break;
      const std::string name = it->path().filename().string();
      if (it->is_directory() &&
          (name == "frames" || name == "vtk" || name == "plots" || name == "report" || name == "cfd")) {
        it.disable_recursion_pending();
        continue;
      }
      if (it->is_regular_file() && name.find("metrics") != std::string::npos && it->path().extension() == ".json") {
        files.push_back(it->path());
      }
    }
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    std::string prefix = fs::relative(f.parent_path(), results, ec).generic_string();
    std::replace(prefix.begin(), prefix.end(), '/', '.');
    if (f.stem() != "metrics") prefix += (prefix == "." ? "" : ".") + f.stem().string();
    if (prefix == ".") prefix = "metrics";
    flatten(row, prefix, read_json_file(f));
  }
  // fill_ratio: the first metric of that name, wherever it is.
  for (const auto& [column, value] : MetricRow(row)) {
    const std::string tail = "fill_ratio";
    if (column.size() >= tail.size() && column.compare(column.size() - tail.size(), tail.size(), tail) == 0 &&
        (column.size() == tail.size() || column[column.size() - tail.size() - 1] == '.')) {
      row.insert(row.begin(), {"fill_ratio", value});
      break;
    }
  }
  return row;
}

SweepTable sweep_table(const SweepPlan& s) {
  std::vector<PointStatus> statuses;
  std::vector<MetricRow> rows;
  std::vector<std::string> columns;
  for (const SweepPoint& p : s.points) {
    statuses.push_back(s.status(p));
    rows.push_back(statuses.back() == PointStatus::done ? point_metrics(s, p) : MetricRow{});
    for (const auto& [c, v] : rows.back()) {
      if (std::find(columns.begin(), columns.end(), c) == columns.end()) columns.push_back(c);
    }
  }
  std::stable_sort(columns.begin(), columns.end(), [](const std::string& a, const std::string& b) {
    auto rank = [](const std::string& c) { return c == "fill_ratio" ? 0 : c.rfind("dem.", 0) == 0 ? 1 : 2; };
    return rank(a) < rank(b);
  });
  SweepTable table;
  std::string& csv = table.csv;
  csv = "point";
  for (const SweepAxis& a : s.axes) csv.append(",").append(csv_field(a.key));
  csv += ",status";
  for (const std::string& c : columns) csv.append(",").append(csv_field(c));
  csv += "\n";
  table.points = Json::array();
  for (size_t i = 0; i < s.points.size(); ++i) {
    const SweepPoint& p = s.points[i];
    csv += p.id;
    for (const std::string& v : p.values) csv.append(",").append(csv_field(v));
    csv += std::string(",") + to_string(statuses[i]);
    for (const std::string& c : columns) {
      std::string value;
      for (const auto& [k, v] : rows[i]) {
        if (k == c) value = v;
      }
      csv.append(",").append(csv_field(value));
    }
    csv += "\n";
    table.done += statuses[i] == PointStatus::done;
    table.points.push_back(
        {{"id", p.id}, {"dir", p.dir.string()}, {"overrides", overrides_json(p)}, {"status", to_string(statuses[i])}});
  }
  return table;
}

}  // namespace diefill::pipeline
