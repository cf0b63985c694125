#include "cfd_cases/start_refit.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cfd_cases/field_file.hpp"
#include "io/atomic_write.hpp"

namespace diefill::cfd {

namespace fs = std::filesystem;

nlohmann::json start_fill_record(const StartFill& start, const ModelSetup& setup) {
  nlohmann::json rows = nlohmann::json::array(), values = nlohmann::json::array();
  for (const StartRow& r : start.rows) {
    rows.push_back({{"box", {r.box.min.x(), r.box.min.y(), r.box.max.x(), r.box.max.y()}}, {"share", r.share}});
  }
  for (const StartValue& v : setup.start_values)
    values.push_back({{"field", v.field}, {"full", v.full}, {"empty", v.empty}});
  return {
      {"fraction", setup.start_solid_fraction}, {"solid_area", start.solid_area}, {"rows", rows}, {"values", values}};
}

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}.", file.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

StartRefit refit_start_fill(const fs::path& case_dir, double thickness, const nlohmann::json& record) {
  StartRefit refit;
  const double fraction = record.at("fraction").get<double>();
  refit.planned_solid_area = record.at("solid_area").get<double>();
  const auto centres = read_vector_field(case_dir / "0" / "C");
  const std::vector<double> volumes = read_scalar_field(case_dir / "0" / "V", centres.size());
  // Each row's area on the mesh: its cells' volumes over the thickness, the
  // cells setFields' boxToCell selects (centre inside the box, edges included).
  double full = 0.0, partial_area = 0.0;
  int partial_rows = 0;
  const nlohmann::json* partial = nullptr;
  for (const nlohmann::json& row : record.at("rows")) {
    const std::vector<double> b = row.at("box").get<std::vector<double>>();
    double area = 0.0;
    for (size_t c = 0; c < centres.size(); ++c) {
      const auto& p = centres[c];
      if (p[0] >= b[0] && p[0] <= b[2] && p[1] >= b[1] && p[1] <= b[3]) area += volumes[c] / thickness;
    }
    const double share = row.at("share").get<double>();
    refit.solid_area_before += area * share * fraction;
    if (share < 1.0) {
      ++partial_rows;
      partial = &row;
      partial_area = area;
      refit.planned_share = refit.share = share;
    } else {
      full += area * fraction;
    }
  }
  refit.solid_area_after = refit.solid_area_before;
  if (partial_rows != 1 || !(partial_area > 0.0)) {
    const std::string why = partial_rows != 1 ? fmt::format(
                                                    "{} rows hold a share of the start fraction (the refit "
                                                    "needs one)",
                                                    partial_rows)
                                              : std::string("no mesh cell has its centre in the partial row's box");
    refit.message =
        fmt::format("start fill kept as planned: {}; the mesh holds {:.6g} m^2 of solid for {:.6g} planned.", why,
                    refit.solid_area_before, refit.planned_solid_area);
    return refit;
  }
  const double share = (refit.planned_solid_area - full) / (partial_area * fraction);
  if (!(share > 0.0 && share <= 1.0)) {
    refit.message = fmt::format(
        "start fill kept as planned: the partial row would need a share of {:.6g} of the "
        "start fraction on the mesh's cells (outside (0, 1]); the mesh holds {:.6g} m^2 of "
        "solid for {:.6g} planned.",
        share, refit.solid_area_before, refit.planned_solid_area);
    return refit;
  }
  if (std::abs(share - refit.planned_share) <= 1e-9 * refit.planned_share) {
    refit.message = fmt::format(
        "start fill as planned: the mesh's cells hold the planned {:.8g} m^2 of solid "
        "(the partial row's share {:.6g} stands to 1e-9).",
        refit.planned_solid_area, share);
    return refit;
  }
  // The partial row's boxToCell entry, found by its box as start_regions writes it.
  // Refitted from the dictionary as written (kept beside it), so a case run again refits the same way.
  const fs::path dict = case_dir / "system" / "setFieldsDict",
                 planned_dict = case_dir / "system" / "setFieldsDict.planned";
  std::string text = read_text(fs::exists(planned_dict) ? planned_dict : dict);
  const std::string as_planned = text;
  const std::vector<double> b = partial->at("box").get<std::vector<double>>();
  const std::string box = fmt::format("box ({} {} -1e3) ({} {} 1e3);", exact_number(b[0]), exact_number(b[1]),
                                      exact_number(b[2]), exact_number(b[3]));
  const size_t at = text.find(box);
  const size_t end = at == std::string::npos ? at : text.find(");", text.find("fieldValues", at));
  if (at == std::string::npos || end == std::string::npos) {
    throw std::runtime_error(
        fmt::format("{}: no boxToCell entry with `{}` (the start fill's partial row); write "
                    "the case again (`diefill cfd`).",
                    dict.string(), box));
  }
  std::string entry = text.substr(at, end - at);
  for (const nlohmann::json& v : record.at("values")) {
    const double full_value = v.at("full").get<double>(), empty_value = v.at("empty").get<double>();
    const std::string field = v.at("field").get<std::string>();
    const std::string old_line =
        fmt::format("volScalarFieldValue {} {}", field,
                    exact_number(empty_value + refit.planned_share * (full_value - empty_value)));
    const size_t line = entry.find(old_line);
    if (line == std::string::npos) {
      throw std::runtime_error(fmt::format(
          "{}: the partial row's entry has no `{}`; write the case again (`diefill cfd`).", dict.string(), old_line));
    }
    entry.replace(
        line, old_line.size(),
        fmt::format("volScalarFieldValue {} {}", field, exact_number(empty_value + share * (full_value - empty_value))));
  }
  text.replace(at, end - at, entry);
  // The entry's comment: the share it now holds.
  const std::string comment = fmt::format("1 row(s), {:.6g} of the start fraction", refit.planned_share);
  const size_t comment_at = text.rfind(comment, at);
  if (comment_at != std::string::npos) {
    text.replace(comment_at, comment.size(),
                 fmt::format("1 row(s), {:.6g} of the start fraction (refitted on the mesh's cells, planned {:.6g})",
                             share, refit.planned_share));
  }
  if (!fs::exists(planned_dict)) io::write_file_atomically(planned_dict, as_planned);
  io::write_file_atomically(dict, text);
  refit.changed = true;
  refit.share = share;
  refit.solid_area_after = full + partial_area * share * fraction;
  refit.message = fmt::format(
      "start fill refitted on the mesh's cells: the partial row's share {:.6g} -> {:.6g} of "
      "the start fraction; solid {:.8g} m^2 on the mesh (planned {:.8g}, {:.8g} before).",
      refit.planned_share, share, refit.solid_area_after, refit.planned_solid_area, refit.solid_area_before);
  return refit;
}

}  // namespace diefill::cfd
