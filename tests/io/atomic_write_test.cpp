// Shows that an atomic write replaces a file whole, and that a write into a
// folder that does not exist fails with the path and leaves nothing behind.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_write.hpp"

namespace diefill::io {
namespace {

TEST(AtomicWrite, ReplacesTheWholeFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("diefill_atomic_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "a.txt";
  write_file_atomically(path, "first version, longer");
  write_file_atomically(path, "second");
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "second");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);  // no temporary left
  std::filesystem::remove_all(dir);
}

TEST(AtomicWrite, DevicesAreWrittenInPlaceNotReplaced) {
  write_file_atomically("/dev/null", "discarded");
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));  // still the device, not a regular file
}

TEST(AtomicWrite, MissingFolderNamesThePath) {
  try {
    write_file_atomically("/nonexistent-folder/x.txt", "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write /nonexistent-folder/x.txt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace diefill::io
