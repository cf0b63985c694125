// io::OutputFolder: a run writes only into a folder it created or wrote
// before, and two runs never hold one folder (flock, released when its holder ends).

#include "io/output_folder.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <functional>
#include <string>

namespace diefill::io {
namespace {

namespace fs = std::filesystem;

fs::path scratch() { return fs::temp_directory_path() / ("diefill-output-folder-" + std::to_string(::getpid())); }

// Nothing left in the temporary folder after the tests.
struct RemoveScratch : ::testing::Environment {
  void TearDown() override { fs::remove_all(scratch()); }
};
const ::testing::Environment* const remove_scratch = ::testing::AddGlobalTestEnvironment(new RemoveScratch);

fs::path fresh(const std::string& name) {
  const fs::path dir = scratch() / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(OutputFolder, CreatesAndMarksAFolderAndClaimsItAgainLater) {
  const fs::path dir = fresh("new");
  { const OutputFolder folder(dir, "test one"); }
  EXPECT_TRUE(fs::exists(dir / OutputFolder::kMarkFile));
  std::ofstream(dir / "result.txt") << "ours";
  const OutputFolder again(dir, "test two");  // marked: ours, whatever else it holds
  EXPECT_TRUE(fs::exists(dir / "result.txt"));
}

TEST(OutputFolder, ASecondHolderIsRefusedWithTheFirstOnesPidAndCommand) {
  // flock locks belong to an open file, so a second holder in this process conflicts as another process would.
  const fs::path dir = fresh("held");
  const OutputFolder first(dir, "diefill dem study.toml --out held");
  const std::string message = message_of([&] { OutputFolder second(dir, "diefill dem other.toml"); });
  EXPECT_NE(message.find("is in use by another run (pid " + std::to_string(::getpid()) +
                         ": diefill dem study.toml --out held)"), std::string::npos) << message;
}

TEST(OutputFolder, AKilledHolderLeavesTheFolderFree) {
  // The kernel releases a flock when its holder dies, even by SIGKILL: no stale lock to clear by hand.
  const fs::path dir = fresh("killed");
  const pid_t child = ::fork();
  if (child == 0) {
    try {
      const OutputFolder held(dir, "child");
      ::kill(::getpid(), SIGKILL);
    } catch (...) {
    }
    ::_exit(1);  // never back into the test runner
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_NO_THROW(OutputFolder(dir, "after the kill"));
}

TEST(OutputFolder, AFolderInsideAnotherRunsFolderIsRefused) {
  // A study holds out/STUDY; a lone `diefill dem --out out/STUDY/dem` started beside it must not write there.
  const fs::path study = fresh("study");
  int ready[2], release[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(release), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    try {
      const OutputFolder held(study, "diefill study s.toml");
      char c = 1;
      if (::write(ready[1], &c, 1) != 1 || ::read(release[0], &c, 1) < 0) ::_exit(1);
    } catch (...) {
    }
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  const std::string message = message_of([&] { OutputFolder inside(study / "dem", "diefill dem s.toml"); });
  EXPECT_NE(message.find("lies inside " + fs::weakly_canonical(study).string() + ", which is in use by another run (pid " +
                         std::to_string(child) + ": diefill study s.toml)"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(study / "dem"));
  ASSERT_EQ(::write(release[1], &c, 1), 1);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_NO_THROW(OutputFolder(study / "dem", "after the study"));  // free once the study has ended
}

TEST(OutputFolder, AFolderInsideOneThisProcessHoldsIsClaimed) {
  // The study's own stages write inside the folder it holds.
  const fs::path study = fresh("own");
  const OutputFolder held(study, "diefill study s.toml");
  EXPECT_NO_THROW(OutputFolder(study / "cfd" / "interfoam", "the study's cfd stage"));
}

TEST(OutputFolder, AFolderOfSomeoneElsesIsRefusedAndLeftUntouched) {
  const fs::path dir = fresh("foreign");
  fs::create_directories(dir);
  std::ofstream(dir / "notes.txt") << "a user's file";
  const std::string message = message_of([&] { OutputFolder folder(dir, "test"); });
  EXPECT_NE(message.find("is not empty and was not written by diefill"), std::string::npos) << message;
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_FALSE(fs::exists(dir / OutputFolder::kLockFile));
  EXPECT_FALSE(fs::exists(dir / OutputFolder::kMarkFile));
  // Unless the caller knows it as its own output of an earlier version.
  EXPECT_NO_THROW(OutputFolder(dir, "test", [](const fs::path& d) { return fs::exists(d / "notes.txt"); }));
}

TEST(OutputFolder, AFileWhereTheFolderShouldBeIsNamed) {
  const fs::path file = fresh("a-file");
  std::ofstream(file) << "x";
  const std::string message = message_of([&] { OutputFolder folder(file, "test"); });
  EXPECT_NE(message.find(file.string() + " exists and is not a folder"), std::string::npos) << message;
  const std::string below = message_of([&] { OutputFolder folder(file / "dem", "test"); });
  EXPECT_NE(below.find("cannot create the output folder " + (file / "dem").string()), std::string::npos) << below;
}

}  // namespace
}  // namespace diefill::io
