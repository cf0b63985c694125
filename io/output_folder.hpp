#pragma once
// An output folder held by one run. It has two parts:
// - a lock: flock on FOLDER/.diefill-lock, which names the holder's pid and
//   command. The kernel releases it when the process ends, even by SIGKILL.
// - a mark: FOLDER/.diefill-output, which says DieFill wrote the folder.
// So two runs never write into one folder (nor one into a folder inside another's), and a run writes only into a folder
// it created or wrote before, never into a user's folder that merely exists.

#include <filesystem>
#include <functional>
#include <string>

namespace diefill::io {

class OutputFolder {
 public:
  static constexpr const char* kLockFile = ".diefill-lock";
  static constexpr const char* kMarkFile = ".diefill-output";

  // Creates `dir` if it is missing. An existing folder is claimed only when it
  // is one of these:
  // - empty;
  // - marked;
  // - a folder that `written_before` says holds this kind of output (written
  //   by a version before the mark).
  // `command`: what the holder is, for the message another run gets.
  // Throws std::runtime_error naming the folder and the fix when:
  // - it is not a folder, or cannot be created or written;
  // - it holds something else;
  // - another run holds it, or a folder above it (with that run's pid and command).
  OutputFolder(const std::filesystem::path& dir, const std::string& command,
               const std::function<bool(const std::filesystem::path&)>& written_before = {});
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::filesystem::path held_path_;  // absolute, for the folders inside it this process claims
  int lock_fd_ = -1;
};

// Whether `dir` holds nothing but an OutputFolder's lock and mark.
bool holds_only_folder_files(const std::filesystem::path& dir);

// This process's command line (/proc/self/cmdline), its words joined by spaces.
std::string this_command();

}  // namespace diefill::io
