#include "cfd_cases/case_writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cfd_cases/start_refit.hpp"
#include "geometry/study_file.hpp"
#include "io/atomic_write.hpp"
#include "io/output_folder.hpp"

namespace diefill::cfd {

namespace fs = std::filesystem;

namespace {

constexpr const char* kStudyFile = "diefill-study.toml";
constexpr const char* kCaseFile = "diefill-case.json";

// The material constants the model took, each with where its value came from
// (the study file, diefill calibrate, or the fallback of a caller that gave neither).
nlohmann::json model_constants(const Study& study, const std::string& model) {
  nlohmann::json j = nlohmann::json::object();
  for (const UsedConstant& c : used_constants(study, model)) {
    j[c.name] = {{"value", c.value},
                 {"source", c.setting->value ? c.setting->source : "fallback: neither set nor calibrated"}};
  }
  return j;
}

std::string foam_header(const std::string& cls, const std::string& location, const std::string& object,
                        const Study& study, const std::string& model) {
  return fmt::format(
      "/*--------------------------------*- C++ -*----------------------------------*\\\n"
      "  DieFill case for study {}, model {} (OpenFOAM v1912).\n"
      "\\*---------------------------------------------------------------------------*/\n"
      "FoamFile\n{{\n    version     2.0;\n    format      ascii;\n    class       {};\n"
      "    location    \"{}\";\n    object      {};\n}}\n"
      "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n",
      study.name, model, cls, location, object);
}

std::string indented(const std::vector<std::string>& lines, int spaces) {
  std::string out;
  for (const std::string& l : lines) out += std::string(spaces, ' ') + l + "\n";
  if (!out.empty()) out.pop_back();
  return out;
}

// Only a folder that DieFill wrote may be replaced wholesale.
void prepare_folder(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw std::runtime_error(dir.string() + ": exists and is not a folder; choose another --out.");
    }
    if (!io::holds_only_folder_files(dir) && !is_case_folder(dir)) {
      throw std::runtime_error(dir.string() + ": is not empty and holds no DieFill case (no " + kStudyFile +
                               "); refusing to overwrite it. Choose another --out or empty it.");
    }
    // The old case goes; an io::OutputFolder's lock and mark stay (the run writing this case may hold them).
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (name == io::OutputFolder::kLockFile || name == io::OutputFolder::kMarkFile) continue;
      fs::remove_all(entry.path(), ec);
      if (ec) throw std::runtime_error(dir.string() + ": cannot remove the old case: " + ec.message() + ".");
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the case folder: " + ec.message() + ".");
}

// One boxToCell per run of rows with the same share (the full rows, then the
// row that holds a share of the start fraction).
std::string start_regions(const ModelSetup& setup, const StartFill& start) {
  std::string out;
  for (size_t k = 0; k < start.rows.size();) {
    size_t end = k + 1;
    while (end < start.rows.size() && start.rows[end].share == start.rows[k].share &&
           start.rows[end].box.min.x() == start.rows[k].box.min.x() &&
           start.rows[end].box.max.x() == start.rows[k].box.max.x()) {
      ++end;
    }
    const Box& top = start.rows[k].box;
    const Box& bottom = start.rows[end - 1].box;
    std::vector<std::string> values;
    for (const StartValue& sv : setup.start_values) {
      values.push_back(fmt::format("volScalarFieldValue {} {}", sv.field, exact_number(sv.at(start.rows[k].share))));
    }
    out += fmt::format(
        "    boxToCell  // {} row(s), {:.6g} of the start fraction\n    {{\n"
        "        box ({} {} -1e3) ({} {} 1e3);\n        fieldValues\n        (\n{}\n        );\n    }}\n",
        end - k, start.rows[k].share, exact_number(top.min.x()), exact_number(bottom.min.y()), exact_number(top.max.x()),
        exact_number(top.max.y()), indented(values, 12));
    k = end;
  }
  if (!out.empty()) out.pop_back();
  return out;
}

// Twice the free-fall time from the top of the start column to the die's
// floor: before it the powder has not landed, and a column at rest at the
// start must not count as at rest.
double default_rest_after(const Study& study, const StartFill& start) {
  const double drop = start.rows.front().box.max.y() - study.die.outline.bounding_box().min.y();
  return 2.0 * std::sqrt(2.0 * drop / 9.81);
}

std::string rest_control(double after, double speed) {
  return fmt::format(
      "    rest\n    {{\n        type            runTimeControl;\n        libs            (utilityFunctionObjects);\n"
      "        timeStart       {};  // cfd.rest_after\n        conditions\n        {{\n            powderAtRest\n"
      "            {{\n                type            minMax;\n                functionObject  powderMotion;\n"
      "                fields          (weightedVolAverage(powderSpeed2Mean));\n                mode            minimum;\n"
      "                value           {};  // cfd.rest_speed^2, (m/s)^2\n            }}\n        }}\n"
      "        satisfiedAction end;\n    }}",
      exact_number(after), exact_number(speed * speed));
}

}  // namespace

StartFill plan_start(const Study& study, const ModelSetup& setup, const BlockMesh& mesh, double powder_solid_area) {
  const Box& region = study.cfd.start_region(study.powder.fill);
  // The heavy gas, or a start region the study gives: the whole region at the model's values.
  if (setup.start_solid_fraction <= 0.0 || study.cfd.fill_region) {
    return whole_region_fill(mesh, region, setup.start_solid_fraction);
  }
  const double solid = powder_solid_area > 0.0 ? powder_solid_area : study.solid_area();
  return plan_start_fill(mesh, region, solid, setup.start_solid_fraction);
}

BlockMesh case_cells(const Study& study) {
  if (study.die.outline.is_rectilinear()) return plan_block_mesh(study.die.outline, study.cfd.cell_size, case_depth(study));
  return plan_snappy_mesh(study.die.outline, study.cfd.cell_size, case_depth(study)).cells_inside;
}

double case_depth(const Study& study) { return study.die.periodic_depth ? 0.0 : study.die.depth; }

std::string case_geometry(const Study& study) {
  if (!study.die.is_3d()) return "2D";
  return study.die.periodic_depth ? "2D, a slice of the DEM's periodic depth" : "3D, front and back walls";
}

bool is_case_folder(const fs::path& dir) { return fs::exists(dir / kStudyFile); }

CaseInfo write_case(const Study& study, const std::string& model_name, const fs::path& case_dir,
                    const CaseOptions& options) {
  const Model& model = find_model(model_name);
  if (options.processors < 1) throw std::invalid_argument("write_case: processors must be >= 1.");
  const ModelSetup setup = model.setup(study);
  const bool snapped = !study.die.outline.is_rectilinear();
  const std::optional<SnappyMesh> snappy =
      snapped ? std::optional(plan_snappy_mesh(study.die.outline, study.cfd.cell_size, case_depth(study))) : std::nullopt;
  const BlockMesh mesh = snapped ? snappy->cells_inside : plan_block_mesh(study.die.outline, study.cfd.cell_size, case_depth(study));

  Variables v = setup.variables;
  v["study_name"] = study.name;
  v["model"] = model.name;
  v["solver"] = model.solver;
  v["end_time"] = exact_number(setup.end_time);
  v["write_interval"] = exact_number(setup.write_interval);
  const bool fixed_step = study.cfd.time_step > 0.0;
  v["adjust_time_step"] = fixed_step ? "no" : "yes";
  // Adaptive: start small, the solver grows the step to maxCo.
  v["delta_t"] = exact_number(fixed_step ? study.cfd.time_step : std::min(1e-4, setup.end_time / 1000.0));
  v["max_co"] = exact_number(setup.max_courant);
  v["max_delta_t"] = exact_number(setup.max_delta_t);
  v["write_control"] = fixed_step ? "runTime" : "adjustable";
  v["np"] = std::to_string(options.processors);
  const StartFill start = plan_start(study, setup, mesh, options.powder_solid_area);
  v["start_regions"] = start_regions(setup, start);
  v["powder_field"] = model.powder_field;
  v["powder_velocity"] = model.powder_velocity;
  v["rest_window"] = exact_number(study.cfd.rest_window);
  // A powder model stops at rest; the heavy gas runs its whole time, as in the thesis.
  const bool stop_at_rest = study.cfd.stop_at_rest && setup.start_solid_fraction > 0.0;
  const double rest_after = study.cfd.rest_after ? *study.cfd.rest_after : default_rest_after(study, start);
  v["rest_control"] = stop_at_rest ? rest_control(rest_after, study.cfd_rest_speed())
                                   : "    // No stop at rest: the run goes on to endTime.";
  v["default_values"] = indented(setup.default_values, 4);
  v["mesh_steps"] = !snapped ? "runApplication blockMesh"
                  : fmt::format("# Slanted edges: blockMesh makes the background box, snappyHexMesh castellates it on\n"
                                "# constant/triSurface/die.stl{}, createPatch names the patches.\n"
                                "runApplication blockMesh\nrunApplication snappyHexMesh -overwrite\n{}"
                                "runApplication createPatch -overwrite\n"
                                "# The cells snapping skewed on even numbers (Debian's v1912 reconstructs the velocity\n"
                                "# wrongly in odd-numbered skewed cells): constant/cellMap is diefill's, written after\n"
                                "# createPatch when diefill runs the case (docs/cfd-models.md, \"The mesh\").\n"
                                "if [ -f constant/cellMap ]; then\n"
                                "    runApplication renumberMesh -overwrite -dict system/renumberMeshDict\n"
                                "else\n"
                                "    echo \"No constant/cellMap (diefill cfd writes it): interFoam may diverge on this mesh.\" >&2\n"
                                "fi",
                                snappy->two_d ? ", extrudeMesh makes it one cell thick"
                                              : ", extrudeMesh extrudes it through the depth",
                                "runApplication extrudeMesh\n"
                                "# snappyHexMesh's refinement records, sized for the slab, not the extruded mesh.\n"
                                "rm -f constant/polyMesh/cellLevel constant/polyMesh/pointLevel "
                                "constant/polyMesh/level0Edge constant/polyMesh/surfaceIndex\n");
  v["solver_steps"] = options.processors > 1
                          ? "runApplication decomposePar -force\n"
                            "# OpenMPI refuses to run as root unless told to; harmless otherwise.\n"
                            "export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1\n"
                            "runParallel $(getApplication)\n"
                            "runApplication reconstructPar"
                          : "runApplication $(getApplication)";

  prepare_folder(case_dir);
  render_templates(model.name, case_dir, v);
  auto write_dictionary = [&](const std::string& name, const std::string& body) {
    io::write_file_atomically(case_dir / "system" / name,
                              foam_header("dictionary", "system", name, study, model.name) + body +
                                  "\n// ************************************************************************* //\n");
  };
  if (!snapped) {
    write_dictionary("blockMeshDict", block_mesh_dict(mesh));
  } else {
    write_dictionary("blockMeshDict", background_block_mesh_dict(*snappy));
    fs::create_directories(case_dir / "constant" / "triSurface");
    io::write_file_atomically(case_dir / "constant" / "triSurface" / "die.stl", die_surface_stl(study.die.outline, *snappy));
    write_dictionary("snappyHexMeshDict", snappy_hex_mesh_dict(*snappy));
    write_dictionary("extrudeMeshDict", extrude_mesh_dict(*snappy));
    write_dictionary("createPatchDict", create_patch_dict(*snappy));
    write_dictionary("renumberMeshDict", renumber_mesh_dict());
  }
  io::write_file_atomically(case_dir / kStudyFile, to_toml(study));
  io::write_file_atomically(case_dir / "case.foam", "");  // for VTK's and ParaView's OpenFOAM reader

  CaseInfo info;
  info.dir = case_dir;
  info.model = model.name;
  info.solver = model.solver;
  info.powder_field = model.powder_field;
  info.powder_density = setup.powder_density;
  info.end_time = setup.end_time;
  info.write_interval = setup.write_interval;
  info.thickness = mesh.z_max - mesh.z_min;
  info.cells = mesh.cell_count();
  info.processors = options.processors;
  info.stop_at_rest = stop_at_rest;
  info.two_d = mesh.two_d;
  info.snapped = snapped;
  info.rest_speed = study.cfd_rest_speed();
  info.rest_after = rest_after;
  info.rest_window = study.cfd.rest_window;
  if (setup.start_solid_fraction > 0.0) {
    info.start_solid_area = start.solid_area;
    const double depth = study.die.is_3d() ? study.die.depth : 1.0;
    info.start_mass = start.solid_area * study.powder.density * depth;
  }
  nlohmann::json j{{"model", info.model},
                         {"solver", info.solver},
                         {"powder_field", info.powder_field},
                         {"powder_density", info.powder_density},
                         {"end_time", info.end_time},
                         {"write_interval", info.write_interval},
                         {"thickness", info.thickness},
                         {"cells", info.cells},
                         {"processors", info.processors},
                         {"start_solid_area", info.start_solid_area},
                         {"start_mass", info.start_mass},
                         {"stop_at_rest", info.stop_at_rest},
                         {"rest_speed", info.rest_speed},
                         {"rest_after", info.rest_after},
                         {"rest_window", info.rest_window},
                         {"two_d", mesh.two_d},
                         {"geometry", case_geometry(study)}};
  if (snapped) j["mesh"] = "snappyHexMesh";  // absent: blockMesh (and so in every case written before)
  // A snapped mesh's start column is refitted on its cells once it is made (start_refit.hpp).
  if (snapped && setup.start_solid_fraction > 0.0 && !study.cfd.fill_region) j["start_fill"] = start_fill_record(start, setup);
  j["constants"] = model_constants(study, model_name);
  io::write_file_atomically(case_dir / kCaseFile, j.dump(2) + "\n");
  return info;
}

CaseInfo read_case_info(const fs::path& case_dir) {
  std::ifstream in(case_dir / kCaseFile);
  if (!in) throw std::runtime_error((case_dir / kCaseFile).string() + ": missing; this is not a case DieFill wrote.");
  const nlohmann::json j = nlohmann::json::parse(in);
  CaseInfo info;
  info.dir = case_dir;
  info.model = j.at("model");
  info.solver = j.at("solver");
  info.powder_field = j.at("powder_field");
  info.powder_density = j.at("powder_density");
  info.end_time = j.at("end_time");
  info.write_interval = j.at("write_interval");
  info.thickness = j.at("thickness");
  info.cells = j.at("cells");
  info.processors = j.at("processors");
  info.start_solid_area = j.value("start_solid_area", 0.0);
  info.start_mass = j.value("start_mass", 0.0);
  info.two_d = j.value("two_d", true);
  info.snapped = j.value("mesh", std::string("blockMesh")) == "snappyHexMesh";
  info.stop_at_rest = j.value("stop_at_rest", false);
  info.rest_speed = j.value("rest_speed", 0.0);
  info.rest_after = j.value("rest_after", 0.0);
  info.rest_window = j.value("rest_window", 0.0);
  return info;
}

}  // namespace diefill::cfd
