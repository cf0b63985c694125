// The readers of powder.fill.from against small hand-written files whose
// values are known: a LAMMPS data file (atom_style sphere or granular) and a
// DieFill frame, 2D and 3D, with velocities and without; each refusal names
// the file, the line where there is one, and what is wrong. Values are
// compared exactly: a decimal number read back is the same double, and a
// frame's doubles are stored as they are.
#include "geometry/initial_state.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/hdf5.hpp"

namespace diefill::geometry {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  // A folder per test process: ctest runs the tests side by side.
  const fs::path dir = fs::temp_directory_path() / ("diefill-initial-state-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

fs::path write_text(const std::string& name, const std::string& text) {
  const fs::path file = scratch(name);
  std::ofstream(file) << text;
  return file;
}

void expect_refused(const fs::path& file, std::initializer_list<std::string> parts) {
  try {
    (void)read_initial_state(file);
    ADD_FAILURE() << "no error for " << file;
  } catch (const InitialStateError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(file.string(), 0), 0u) << "message does not start with the file: " << message;
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' missing from: " << message;
    }
  }
}

// Written as LAMMPS 29Sep2021's write_data writes a 2D bed: atoms out of id
// order, a Velocities section, the style as a comment after Atoms.
const std::string kSphere2d = R"(LAMMPS data file via write_data, version 29 Sep 2021

3 atoms
1 atom types

0 0.2 xlo xhi
0 0.3 ylo yhi
-0.5 0.5 zlo zhi

Atoms # sphere

3 1 0.01 7800 0.15 0.05 0 0 0 0
1 1 0.008 7800 0.05 0.05 0 0 0 0
2 1 0.009 7800 0.10 0.05 0 0 0 0

Velocities

1 0.1 -0.2 0 0 0 3.5
3 0 0 0 0 0 -1
2 0.25 0 0 0 0 0
)";

TEST(InitialState, LammpsSphereFileIn2D) {
  const InitialState s = read_initial_state(write_text("sphere2d.data", kSphere2d));
  EXPECT_EQ(s.format, "LAMMPS data file");
  EXPECT_EQ(s.dimension, 0);  // a data file says none
  ASSERT_EQ(s.particles.size(), 3u);
  EXPECT_EQ(s.particles[0].id, 1);  // sorted by id
  EXPECT_EQ(s.particles[2].id, 3);
  EXPECT_EQ(s.particles[0].radius, 0.004);  // half the diameter
  EXPECT_EQ(s.particles[2].radius, 0.005);
  EXPECT_EQ(s.particles[1].position, Eigen::Vector3d(0.10, 0.05, 0.0));
  EXPECT_EQ(s.particles[0].velocity, Eigen::Vector3d(0.1, -0.2, 0.0));
  EXPECT_EQ(s.particles[0].spin, Eigen::Vector3d(0.0, 0.0, 3.5));
  EXPECT_EQ(s.particles[2].spin.z(), -1.0);
}

// LIGGGHTS' granular style, 3D, image flags, a Masses section to skip, no
// Velocities: the atoms are at rest.
TEST(InitialState, LiggghtsGranularFileIn3DWithImageFlagsAndNoVelocities) {
  const std::string text = R"(LIGGGHTS data file
# a comment line in the header
2 atoms
2 atom types
0 0.2 xlo xhi
0 0.3 ylo yhi
0 0.04 zlo zhi

Masses

1 1.0
2 1.0

Atoms # granular

1 1 0.01 7800 0.05 0.10 0.02 0 0 0   # a trailing comment
2 2 0.01 7800 0.10 0.10 0.01 0 0 1
)";
  const InitialState s = read_initial_state(write_text("granular3d.data", text));
  ASSERT_EQ(s.particles.size(), 2u);
  EXPECT_EQ(s.particles[0].position, Eigen::Vector3d(0.05, 0.10, 0.02));
  // Image flag 1 along z: one box length (0.04 m) further.
  EXPECT_DOUBLE_EQ(s.particles[1].position.z(), 0.01 + 0.04);  // one addition: within a rounding
  EXPECT_EQ(s.particles[1].velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.particles[1].spin, Eigen::Vector3d::Zero());
}

TEST(InitialState, DigestIsFnv1aOfTheBytes) {
  // FNV-1a 64's published test vectors: "" and "a".
  EXPECT_EQ(file_digest(""), "fnv1a64:cbf29ce484222325:0");
  EXPECT_EQ(file_digest("a"), "fnv1a64:af63dc4c8601ec8c:1");
  const fs::path file = write_text("digest.data", kSphere2d);
  EXPECT_EQ(read_initial_state(file).digest, file_digest(kSphere2d));
}

// A frame as dem/io/frame.cpp writes one (only what the reader takes).
fs::path write_frame(const std::string& name, int dim, bool format = true) {
  const fs::path file = scratch(name);
  io::Hdf5File f = io::Hdf5File::create(file);
  if (format) f.set_attribute("/", "format", std::string("diefill-dem-frame-1"));
  f.set_attribute("/", "dimension", int64_t{dim});
  const std::vector<int64_t> ids{7, 2};
  const auto d = static_cast<hsize_t>(dim);
  std::vector<double> position, velocity, spin;
  for (int i = 0; i < 2; ++i) {
    for (int a = 0; a < dim; ++a) {
      position.push_back(0.01 * (i + 1) + 0.001 * a);
      velocity.push_back(-0.5 * i + 0.1 * a);
    }
    for (int a = 0; a < (dim == 2 ? 1 : 3); ++a) spin.push_back(10.0 * i + a);
  }
  f.write("particles/id", ids);
  f.write("particles/position", position, {2, d});
  f.write("particles/velocity", velocity, {2, d});
  if (dim == 2) {
    f.write("particles/spin", spin);
  } else {
    f.write("particles/spin", spin, {2, 3});
  }
  f.write("particles/radius", std::vector<double>{0.004, 0.0045});
  f.close();
  return file;
}

TEST(InitialState, DieFillFrameIn2D) {
  const InitialState s = read_initial_state(write_frame("frame2d.h5", 2));
  EXPECT_EQ(s.format, "DieFill frame");
  EXPECT_EQ(s.dimension, 2);
  ASSERT_EQ(s.particles.size(), 2u);
  // Row 1 (id 2) comes first once sorted.
  EXPECT_EQ(s.particles[0].id, 2);
  EXPECT_EQ(s.particles[0].position, Eigen::Vector3d(0.02, 0.02 + 0.001, 0.0));
  EXPECT_EQ(s.particles[0].velocity, Eigen::Vector3d(-0.5, -0.5 + 0.1, 0.0));
  EXPECT_EQ(s.particles[0].spin, Eigen::Vector3d(0.0, 0.0, 10.0));
  EXPECT_EQ(s.particles[0].radius, 0.0045);
  EXPECT_EQ(s.particles[1].id, 7);
  EXPECT_EQ(s.particles[1].radius, 0.004);
}

TEST(InitialState, DieFillFrameIn3D) {
  const InitialState s = read_initial_state(write_frame("frame3d.h5", 3));
  EXPECT_EQ(s.dimension, 3);
  ASSERT_EQ(s.particles.size(), 2u);
  EXPECT_EQ(s.particles[1].position, Eigen::Vector3d(0.01, 0.011, 0.012));
  EXPECT_EQ(s.particles[0].spin, Eigen::Vector3d(10.0, 11.0, 12.0));
}

TEST(InitialStateErrors, EachNamesTheFileAndWhatIsWrong) {
  expect_refused(scratch("absent.data"), {"no such file"});
  expect_refused(write_text("prose.txt", "A title\nthis is no data file\n"),
                 {":2:", "\"this is no data file\" is neither a header line"});
  expect_refused(write_text("no-atoms.data", "title\n3 atoms\n"), {"has no Atoms section"});
  expect_refused(write_frame("not-a-frame.h5", 2, false), {"an HDF5 file, but no DieFill frame", "absent"});
  // An Atoms line of 6 columns on line 6.
  expect_refused(write_text("columns.data", "title\n1 atoms\n\nAtoms\n\n1 1 0.01 7800 0.05 0.05\n"),
                 {":6:", "7 columns", "this one has 6"});
  expect_refused(write_text("twice.data", "title\n2 atoms\n\nAtoms\n\n4 1 0.01 7800 0 0 0\n4 1 0.01 7800 1 0 0\n"),
                 {":7:", "atom-ID 4 appears twice"});
  expect_refused(write_text("short.data", "title\n3 atoms\n\nAtoms\n\n1 1 0.01 7800 0 0 0\n"),
                 {"ends early", "promises 3 lines"});
  expect_refused(write_text("stray-velocity.data",
                            "title\n1 atoms\n\nAtoms\n\n1 1 0.01 7800 0 0 0\n\nVelocities\n\n9 0 0 0 0 0 0\n"),
                 {":10:", "atom-ID 9, which Atoms does not list"});
  expect_refused(write_text("bonds.data", "title\n1 atoms\n\nAtoms\n\n1 1 0.01 7800 0 0 0\n\nBonds\n\n1 1 1 1\n"),
                 {"\"Bonds\" is neither"});
  expect_refused(write_text("zero.data", "title\n1 atoms\n\nAtoms\n\n1 1 0 7800 0 0 0\n"), {"diameter 0"});
}

}  // namespace
}  // namespace diefill::geometry
