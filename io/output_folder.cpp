#include "io/output_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_write.hpp"

namespace diefill::io {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

bool holds_only_folder_files(const fs::path& dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name != OutputFolder::kLockFile && name != OutputFolder::kMarkFile) return false;
  }
  return !ec;
}

std::string this_command() {
  std::string words = read_text("/proc/self/cmdline");
  while (!words.empty() && words.back() == '\0') words.pop_back();
  for (char& c : words) {
    if (c == '\0') c = ' ';
  }
  return words;
}

OutputFolder::OutputFolder(const fs::path& dir, const std::string& command,
                           const std::function<bool(const fs::path&)>& written_before)
    : dir_(dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw std::runtime_error(dir.string() + " exists and is not a folder; choose another --out.");
  }
  const bool existed = fs::is_directory(dir, ec);
  if (existed) {
    // Checked before anything is written there: a folder of someone else's stays untouched.
    const bool ours = fs::exists(dir / kMarkFile, ec) || holds_only_folder_files(dir) ||
                      (written_before && written_before(dir));
    if (!ours) {
      throw std::runtime_error(dir.string() + " is not empty and was not written by diefill (it has no " + kMarkFile +
                               "); refusing to write into it. Choose another --out, or empty it.");
    }
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create the output folder " + dir.string() + ": " + ec.message() + ".");
  }
  const fs::path lock = dir / kLockFile;
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) {
    throw std::runtime_error("the output folder " + dir.string() + " is not writable (" + std::strerror(errno) +
                             "); give another with --out.");
  }
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (error != EWOULDBLOCK) {
      throw std::runtime_error("cannot lock the output folder " + dir.string() + ": " + std::strerror(error) + ".");
    }
    std::string holder = read_text(lock);
    while (!holder.empty() && holder.back() == '\n') holder.pop_back();
    throw std::runtime_error(dir.string() + " is in use by another run (" + (holder.empty() ? "pid unknown" : holder) +
                             "); wait for it to end, or choose another --out.");
  }
  // Who holds it, for the message another run gets; the lock itself is the flock.
  const std::string holder = "pid " + std::to_string(::getpid()) + ": " + command + "\n";
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, holder.data(), holder.size(), 0) < 0) {
    // Informational only: the lock holds without it.
  }
  if (!fs::exists(dir / kMarkFile, ec)) write_file_atomically(dir / kMarkFile, "written by diefill\n");
}

OutputFolder::~OutputFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

}  // namespace diefill::io
