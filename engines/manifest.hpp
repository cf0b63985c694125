#pragma once
// What `diefill export` wrote, saved beside the deck as diefill-export.json:
// the study it came from (its resolved text, to refuse another study's dumps),
// the engine's time step and dump interval (LIGGGHTS' dumps carry no time),
// and which wall fix carries which outline edges (to map wall forces back).

#include <filesystem>
#include <string>
#include <vector>

namespace diefill::engines {

enum class Engine { lammps, liggghts };
std::string engine_name(Engine engine);
// "lammps" or "liggghts"; throws std::runtime_error naming what is allowed.
Engine engine_from_name(const std::string& name);

// One wall of the deck: a fix (LAMMPS: a block region's fix wall/gran/region; LIGGGHTS:
// the mesh's fix, or a front/back plane) and the outline edges it carries (-1: the
// front wall, -2: the back wall in 3D).
struct WallFix {
  std::string id;
  std::vector<int> edges;
};

struct ExportManifest {
  static constexpr const char* format_name = "diefill-engine-export-1";
  Engine engine = Engine::lammps;
  std::string study_name;
  std::string study_text;      // the study file and its overrides, as loaded
  std::string study_resolved;  // to_toml of the study: every key's value
  int dimension = 2;
  double depth = 0.0;       // 3D: the die's depth (m); 0 in 2D
  bool periodic_z = false;  // 3D: the die repeats along z
  double time_step = 0.0;   // s
  long dump_every = 0;      // steps between dumps
  long steps = 0;           // steps the deck runs
  int particles = 0;
  std::string dump_folder = "dump";
  std::vector<WallFix> walls;
  // What the engine does differently from DieFill for this study (docs/engines.md).
  std::vector<std::string> differences;
};

void write_manifest(const std::filesystem::path& file, const ExportManifest& manifest);
// Throws std::runtime_error naming the file and what is missing or wrong.
ExportManifest read_manifest(const std::filesystem::path& file);

}  // namespace diefill::engines
