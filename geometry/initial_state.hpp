#pragma once
// The particles a study starts from when powder.fill.from names a file: a
// LAMMPS or LIGGGHTS data file (atom_style sphere or granular) or a DieFill
// frame, told apart by their content. Read when the study is loaded, so that
// every count and mass of the study (Study::particle_count, solid_area)
// includes them and a bad file is refused before anything runs.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace diefill {

struct InitialParticle {
  std::int64_t id = 0;                                 // the file's
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m; z = 0 for a disk
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d spin = Eigen::Vector3d::Zero();      // rad/s; a disk's along z
  double radius = 0.0;                                 // m
};

struct InitialState {
  std::filesystem::path file;
  std::string format;                      // "LAMMPS data file" or "DieFill frame", for messages
  int dimension = 0;                       // a frame's: 2 or 3; a data file says none (0)
  std::vector<InitialParticle> particles;  // ascending id, each id once
  std::string digest;                      // of the file's bytes (file_digest)
};

// What is wrong with a file, its line where it has one; the study reader
// puts the study file and the key in front.
struct InitialStateError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace geometry {

// Reads `file`: an HDF5 file (by its signature) as a DieFill frame, anything
// else as a LAMMPS data file. Throws InitialStateError.
InitialState read_initial_state(const std::filesystem::path& file);

// The two readers, on the file's bytes already read (initial_state_lammps.cpp,
// initial_state_frame.cpp). Particles in file order; read_initial_state sorts.
InitialState read_lammps_data(const std::filesystem::path& file, const std::string& text);
InitialState read_dem_frame(const std::filesystem::path& file);

// "fnv1a64:HEX:SIZE": FNV-1a (64 bits) of the bytes and their count. It pins
// the file's content in the resolved study, so that a resumed run or a later
// stage sees when the file changed (no cryptographic strength needed).
std::string file_digest(const std::string& bytes);

}  // namespace geometry
}  // namespace diefill
