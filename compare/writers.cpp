#include "compare/writers.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkXMLImageDataWriter.h>

#include <cmath>
#include <stdexcept>

#include "io/atomic_write.hpp"
#include "io/hdf5.hpp"

namespace diefill::compare {

namespace {

// JSON has no NaN: a value a method cannot give is null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json stats(const MethodStats& s) {
  return {{"fill_fraction", number(s.fill_fraction)},
          {"density_mean", number(s.density_mean)},
          {"density_std", number(s.density_std)}};
}

// An unbounded interval's end (or saturation at infinite depth) is null.
nlohmann::json janssen(const JanssenFit& j) {
  return {{"points", j.points},
          {"effective_points", number(j.effective_points)},
          {"k_mu", number(j.k_mu)},
          {"k_mu_low", number(j.k_mu_low)},
          {"k_mu_high", number(j.k_mu_high)},
          {"arching_measurable", j.arching_measurable()},
          {"saturation_depth", number(j.saturation_depth)},
          {"saturation_stress", number(j.saturation_stress)},
          {"rms_residual", number(j.rms_residual)}};
}

nlohmann::json fill_shape(const FillShape& f) {
  return {{"dem_empty_share", number(f.dem_empty_share)},
          {"cfd_empty_share", number(f.cfd_empty_share)},
          {"overlap", number(f.overlap)},
          {"dem_cavity_share", number(f.dem_cavity_share)},
          {"cfd_cavity_share", number(f.cfd_cavity_share)},
          {"cell_share", number(f.cell_share)},
          {"uncovered_share", number(f.uncovered_share)},
          {"dem_filled_uncovered_share", number(f.dem_filled_uncovered_share)},
          {"density_correlation", number(f.density_correlation)},
          {"density_rms_difference", number(f.density_rms_difference)}};
}

nlohmann::json packed_density(const PackedDensity& p) {
  return {{"cells", p.cells},          {"dem_mean", number(p.dem_mean)},   {"cfd_mean", number(p.cfd_mean)},
          {"bias", number(p.bias)},    {"bias_error", number(p.bias_error)},
          {"rms_difference", number(p.rms_difference)}};
}

nlohmann::json density_variation(const DensityVariation& v) {
  nlohmann::json out = {{"cells", v.cells},
                        {"dem_interior_cells", v.dem_interior_cells},
                        {"cfd_interior_cells", v.cfd_interior_cells},
                        {"cell_size", v.cell_size}};
  if (!v.not_available.empty()) {
    out["not_available"] = v.not_available;
    return out;
  }
  out.update({{"dem_cv", number(v.dem_cv)},
              {"cfd_cv", number(v.cfd_cv)},
              {"dem_cv_detrended", number(v.dem_cv_detrended)},
              {"cfd_cv_detrended", number(v.cfd_cv_detrended)},
              {"dem_cv_error", number(v.dem_cv_error)},
              {"cfd_cv_error", number(v.cfd_cv_error)}});
  return out;
}

nlohmann::json rest(const MethodRest& r) {
  if (!r.known) return {{"known", false}, {"rms_speed", number(r.rms_speed)}};
  return {{"known", true},
          {"at_rest", r.at_rest},
          {"run_end", r.run_end},
          {"run_end_time", number(r.run_end_time)},
          {"rms_speed", number(r.rms_speed)},
          {"threshold", number(r.threshold)}};
}

nlohmann::json replicates(const ReplicateSpread& r) {
  nlohmann::json out = {{"runs", r.seeds.size()}, {"seeds", r.seeds}};
  if (r.seeds.size() < 2) return out;
  nlohmann::json values, mean, std;
  for (size_t k = 0; k < r.names.size(); ++k) {
    nlohmann::json v = nlohmann::json::array();
    for (double x : r.values[k]) v.push_back(number(x));
    values[r.names[k]] = v;
    mean[r.names[k]] = number(r.mean[k]);
    std[r.names[k]] = number(r.std[k]);
  }
  out.update({{"values", values}, {"mean", mean}, {"std", std}});
  return out;
}

}  // namespace

void write_vti(const std::filesystem::path& path, const GridFields& f) {
  vtkNew<vtkImageData> image;
  // Points at cell corners, so that the data are cell data of the grid's cells.
  image->SetDimensions(f.grid.nx + 1, f.grid.ny + 1, 1);
  image->SetOrigin(f.grid.origin.x(), f.grid.origin.y(), 0.0);
  image->SetSpacing(f.grid.spacing, f.grid.spacing, 1.0);
  for (const auto& [name, values] : f.scalar_fields()) {
    vtkNew<vtkDoubleArray> array;
    array->SetName(name.c_str());
    array->SetNumberOfValues(static_cast<vtkIdType>(values->size()));
    for (size_t c = 0; c < values->size(); ++c) array->SetValue(static_cast<vtkIdType>(c), (*values)[c]);
    image->GetCellData()->AddArray(array);
  }
  for (const auto& [name, values] : f.vector_fields()) {
    vtkNew<vtkDoubleArray> array;
    array->SetName(name.c_str());
    array->SetNumberOfComponents(3);
    for (const auto& v : *values) array->InsertNextTuple3(v.x(), v.y(), 0.0);
    image->GetCellData()->AddArray(array);
  }
  const std::filesystem::path temporary = path.string() + ".tmp." + std::to_string(::getpid());
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetFileName(temporary.c_str());
  writer->SetInputData(image);
  if (writer->Write() != 1) {
    std::filesystem::remove(temporary);
    throw std::runtime_error("cannot write " + path.string() + " (disk full or folder not writable?).");
  }
  std::filesystem::rename(temporary, path);
}

nlohmann::json metrics_json(const Metrics& m, const Provenance& p, const GridFields& f) {
  nlohmann::json regions = nlohmann::json::object();
  for (const auto& r : m.regions) {
    regions[r.name] = {{"dem", stats(r.dem)}, {"cfd", stats(r.cfd)}, {"covered_share", number(r.covered_share)}};
  }
  const auto mass_or_na = [](double v) { return v > 0.0 || v == 0.0 ? number(v) : nlohmann::json("n/a"); };
  const bool cfd_powder = p.cfd_start_mass > 0.0;
  nlohmann::json fluctuations = nlohmann::json::array();
  for (const auto& row : m.dem_fluctuations) {
    fluctuations.push_back({{"length", row.length}, {"cells", row.cells}, {"mean", number(row.mean)}, {"cv", number(row.cv)}});
  }
  return {{"study", p.study_name},
          {"model", p.model},
          {"inputs", {{"dem_frame", p.dem_frame.string()}, {"dem_time", p.dem_time},
                      {"dem_source", p.dem_source}, {"dem_source_dir", p.dem_source_dir.string()},
                      {"cfd_case", p.cfd_case.string()}, {"cfd_time", p.cfd_time}}},
          {"rest", {{"dem", rest(p.dem_rest)}, {"cfd", rest(p.cfd_rest)}}},
          {"start_mass", {{"dem", number(p.dem_start_mass)},
                          {"cfd", cfd_powder ? number(p.cfd_start_mass) : nlohmann::json("n/a")}}},
          {"dem_mass_departed", number(p.dem_mass_departed)},
          {"mass", {{"dem", {{"start", number(p.dem_start_mass)}, {"in_die", number(p.dem_mass)},
                             {"departed", number(p.dem_mass_departed)}}},
                    {"cfd", cfd_powder ? nlohmann::json{{"start", number(p.cfd_start_mass)},
                                                        {"start_planned", mass_or_na(p.cfd_planned_start_mass)},
                                                        {"in_die", number(p.cfd_mass)},
                                                        {"left", number(p.cfd_start_mass - p.cfd_mass)}}
                                       : nlohmann::json("n/a")}}},
          {"mesh", {{"die_area", number(m.mesh.die_area)}, {"meshed_area", number(m.mesh.meshed_area)},
                    {"area_error", number(m.mesh.area_error())}, {"covered_share", number(m.mesh.covered_share)}}},
          {"grid", {{"nx", f.grid.nx}, {"ny", f.grid.ny}, {"spacing", f.grid.spacing},
                    {"origin", {f.grid.origin.x(), f.grid.origin.y()}}}},
          {"regions", regions},
          {"fill_shape", fill_shape(m.fill_shape)},
          {"packed_density", packed_density(m.packed_density)},
          {"density_variation", density_variation(m.density_variation)},
          {"profile", {{"region", m.profile_region}, {"width", m.profile_width}, {"janssen_width", m.janssen_width}, {"depth", number(m.profile_depth)}, {"bulk_density", number(m.bulk_density)},
                       {"cfd_bulk_density", number(m.cfd_bulk_density)},
                       {"dem_stress", "vertical stress sigma_yy"}, {"cfd_stress", m.cfd_stress_measure},
                       {"janssen_dem", janssen(m.janssen_dem)}, {"janssen_cfd", janssen(m.janssen_cfd)},
                       {"dem_weight_ratio", number(m.dem_weight_ratio)}, {"cfd_weight_ratio", number(m.cfd_weight_ratio)},
                       {"dem_weight_bottom", number(m.dem_weight_bottom)},
                       {"cfd_weight_bottom", number(m.cfd_weight_bottom)}}},
          {"dem_fluctuations", fluctuations},
          {"dem_replicates", replicates(m.dem_replicates)}};
}

void write_compare_outputs(const std::filesystem::path& dir, const GridFields& f, const Metrics& m,
                           const Provenance& p) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the output folder " + dir.string() + ": " + ec.message() + ".");
  const nlohmann::json json = metrics_json(m, p, f);
  io::write_file_atomically(dir / "metrics.json", json.dump(2) + "\n");

  std::string csv = "y,dem_depth,cfd_depth,dem_vertical_stress,dem_mean_stress,cfd_pressure,cfd_solids_pressure,"
                    "cfd_stress,hydrostatic,janssen_dem,janssen_cfd,dem_weight_above,cfd_weight_above\n";
  for (const auto& r : m.profile) {
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.y, r.dem_depth, r.cfd_depth, r.dem_vertical_stress,
                       r.dem_mean_stress, r.cfd_pressure, r.cfd_solids_pressure, r.cfd_stress, r.hydrostatic,
                       r.janssen_dem, r.janssen_cfd, r.dem_weight_above, r.cfd_weight_above);
  }
  io::write_file_atomically(dir / "profiles.csv", csv);

  const hsize_t ny = static_cast<hsize_t>(f.grid.ny), nx = static_cast<hsize_t>(f.grid.nx);
  io::write_hdf5_atomically(dir / "compare.h5", [&](io::Hdf5File& h5) {
    h5.set_attribute("/", "format", std::string("diefill-compare-1"));
    h5.set_attribute("/", "study_name", p.study_name);
    h5.set_attribute("/", "study_text", p.study_text);
    h5.set_attribute("/", "study_resolved", p.study_resolved);
    h5.set_attribute("/", "model", p.model);
    h5.set_attribute("/", "dem_frame", p.dem_frame.string());
    h5.set_attribute("/", "dem_time", p.dem_time);
    h5.set_attribute("/", "dem_source", p.dem_source);
    h5.set_attribute("/", "cfd_case", p.cfd_case.string());
    h5.set_attribute("/", "cfd_time", p.cfd_time);
    h5.set_attribute("/", "metrics", json.dump());
    h5.set_attribute("grid", "spacing", f.grid.spacing);
    h5.set_attribute("grid", "origin_x", f.grid.origin.x());
    h5.set_attribute("grid", "origin_y", f.grid.origin.y());
    h5.set_attribute("grid", "nx", int64_t{f.grid.nx});
    h5.set_attribute("grid", "ny", int64_t{f.grid.ny});
    // Fields as ny x nx arrays (row j = y index), x fastest as in the grid's index.
    for (const auto& [name, values] : f.scalar_fields()) h5.write("fields/" + name, *values, {ny, nx});
    for (const auto& [name, values] : f.vector_fields()) {
      std::vector<double> flat;
      for (const auto& v : *values) flat.insert(flat.end(), {v.x(), v.y()});
      h5.write("fields/" + name, flat, {ny, nx, 2});
    }
    std::vector<double> profile;
    for (const auto& r : m.profile) {
      profile.insert(profile.end(), {r.y, r.dem_depth, r.cfd_depth, r.dem_vertical_stress, r.dem_mean_stress,
                                     r.cfd_pressure, r.cfd_solids_pressure, r.cfd_stress, r.hydrostatic, r.janssen_dem,
                                     r.janssen_cfd});
    }
    h5.write("profiles", profile, {m.profile.size(), 11});
    h5.set_attribute("profiles", "columns",
                     std::string("y,dem_depth,cfd_depth,dem_vertical_stress,dem_mean_stress,cfd_pressure,"
                                 "cfd_solids_pressure,cfd_stress,hydrostatic,janssen_dem,janssen_cfd"));
  });
  write_vti(dir / "compare.vti", f);
}

}  // namespace diefill::compare
