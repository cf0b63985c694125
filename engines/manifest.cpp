#include "engines/manifest.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/atomic_write.hpp"

namespace diefill::engines {

std::string engine_name(Engine engine) { return engine == Engine::lammps ? "lammps" : "liggghts"; }

Engine engine_from_name(const std::string& name) {
  if (name == "lammps") return Engine::lammps;
  if (name == "liggghts") return Engine::liggghts;
  throw std::runtime_error("unknown engine '" + name + "': allowed are lammps, liggghts");
}

void write_manifest(const std::filesystem::path& file, const ExportManifest& m) {
  nlohmann::ordered_json j;
  j["format"] = ExportManifest::format_name;
  j["engine"] = engine_name(m.engine);
  j["study_name"] = m.study_name;
  j["dimension"] = m.dimension;
  j["depth"] = m.depth;
  j["periodic_z"] = m.periodic_z;
  j["time_step"] = m.time_step;
  j["dump_every"] = m.dump_every;
  j["steps"] = m.steps;
  j["particles"] = m.particles;
  j["dump_folder"] = m.dump_folder;
  nlohmann::ordered_json walls = nlohmann::ordered_json::array();
  for (const auto& w : m.walls) walls.push_back({{"id", w.id}, {"edges", w.edges}});
  j["walls"] = walls;
  j["differences"] = m.differences;
  j["study_text"] = m.study_text;
  j["study_resolved"] = m.study_resolved;
  io::write_file_atomically(file, j.dump(2) + "\n");
}

ExportManifest read_manifest(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string() + ": no such file (written by diefill export)");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file.string() + ": not JSON: " + e.what());
  }
  auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) throw std::runtime_error(file.string() + ": key '" + key + "' is missing");
    return j.at(key);
  };
  try {
    if (need("format").get<std::string>() != ExportManifest::format_name) {
      throw std::runtime_error(file.string() + ": format '" + j.at("format").get<std::string>() + "', expected " +
                               ExportManifest::format_name);
    }
    ExportManifest m;
    m.engine = engine_from_name(need("engine").get<std::string>());
    m.study_name = need("study_name").get<std::string>();
    m.dimension = need("dimension").get<int>();
    m.depth = need("depth").get<double>();
    m.periodic_z = need("periodic_z").get<bool>();
    m.time_step = need("time_step").get<double>();
    m.dump_every = need("dump_every").get<long>();
    m.steps = need("steps").get<long>();
    m.particles = need("particles").get<int>();
    m.dump_folder = need("dump_folder").get<std::string>();
    for (const auto& w : need("walls"))
      m.walls.push_back({w.at("id").get<std::string>(), w.at("edges").get<std::vector<int>>()});
    m.differences = need("differences").get<std::vector<std::string>>();
    m.study_text = need("study_text").get<std::string>();
    m.study_resolved = need("study_resolved").get<std::string>();
    if (m.dimension != 2 && m.dimension != 3) throw std::runtime_error(file.string() + ": dimension must be 2 or 3");
    if (!(m.time_step > 0.0) || m.dump_every <= 0) {
      throw std::runtime_error(file.string() + ": time_step and dump_every must be positive");
    }
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

}  // namespace diefill::engines
