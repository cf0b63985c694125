// Shows that datasets and attributes written through the HDF5 layer read back
// exactly, and that an atomic write that fails leaves neither file nor temporary.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "io/hdf5.hpp"

namespace diefill::io {
namespace {

const struct RemoveAtExit {  // the tests' folder goes when the test program ends
  ~RemoveAtExit() {
    std::filesystem::remove_all(std::filesystem::temp_directory_path() / ("diefill_io_test_" + std::to_string(::getpid())));
  }
} remove_at_exit;

std::filesystem::path temp_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("diefill_io_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Hdf5, DatasetsAndAttributesRoundTripExactly) {
  const auto path = temp_dir() / "roundtrip.h5";
  const std::vector<double> xy{0.1, 0.2, 1e-300, -3.5, 7.0, 1.0 / 3.0};
  const std::vector<int64_t> ids{5, -1, 9007199254740993};
  write_hdf5_atomically(path, [&](Hdf5File& f) {
    f.write("frame/position", xy, {3, 2});
    f.write("frame/id", ids);
    f.set_attribute("frame", "time", 0.125);
    f.set_attribute("frame", "cycle", int64_t{42});
    f.set_attribute("/", "study", std::string("name = \"x\"\n"));
  });
  const Hdf5File f = Hdf5File::open_read(path);
  std::vector<hsize_t> shape;
  EXPECT_EQ(f.read_doubles("frame/position", &shape), xy);
  EXPECT_EQ(shape, (std::vector<hsize_t>{3, 2}));
  EXPECT_EQ(f.read_integers("frame/id"), ids);
  EXPECT_EQ(f.double_attribute("frame", "time"), 0.125);
  EXPECT_EQ(f.integer_attribute("frame", "cycle"), 42);
  EXPECT_EQ(f.string_attribute("/", "study"), "name = \"x\"\n");
  EXPECT_TRUE(f.exists("frame/id"));
  EXPECT_FALSE(f.exists("frame/nothing"));
  EXPECT_FALSE(f.exists("nothing/at/all"));
  EXPECT_THROW(f.read_doubles("frame/nothing"), std::runtime_error);
}

TEST(Hdf5, FailedWriteLeavesNothing) {
  const auto dir = temp_dir() / "failed";
  std::filesystem::create_directories(dir);
  const auto path = dir / "partial.h5";
  EXPECT_THROW(write_hdf5_atomically(path, [](Hdf5File& f) {
                 f.write("a", std::vector<double>{1.0});
                 throw std::runtime_error("interrupted");
               }),
               std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "a file or temporary was left behind";
}

TEST(Hdf5, UnreadableFilesGetClearErrors) {
  const auto path = temp_dir() / "not.h5";
  { std::ofstream(path) << "not hdf5"; }
  EXPECT_THROW(Hdf5File::open_read(path), std::runtime_error);
  EXPECT_THROW(Hdf5File::open_read(temp_dir() / "missing.h5"), std::runtime_error);
}

}  // namespace
}  // namespace diefill::io
