#include "io/output_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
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

std::string holder_of(const fs::path& lock) {
  std::string holder = read_text(lock);
  while (!holder.empty() && holder.back() == '\n') holder.pop_back();
  return holder.empty() ? "pid unknown" : holder;
}

// The folders this process holds. A lock is per open file, so this process's
// own hold on a folder would look like another run's to a folder inside it.
std::mutex held_mutex;
std::set<fs::path>& held_here() {
  static std::set<fs::path> held;
  return held;
}

fs::path absolute_path(const fs::path& dir) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(dir), ec);
  return ec ? fs::absolute(dir).lexically_normal() : p;
}

// Throws when a folder above `dir` is held by another run (a study writing
// out/STUDY, while `diefill dem --out out/STUDY/dem` is started beside it).
void refuse_inside_held_folder(const fs::path& dir) {
  const fs::path path = absolute_path(dir);
  for (fs::path above = path.parent_path(); !above.empty(); above = above.parent_path()) {
    {
      const std::lock_guard<std::mutex> guard(held_mutex);
      if (held_here().count(above)) return;  // this process holds it, and so what is inside
    }
    const fs::path lock = above / OutputFolder::kLockFile;
    const int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
      // A shared lock is refused only while someone holds the exclusive one.
      const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
      ::close(fd);
      if (held) {
        throw std::runtime_error(dir.string() + " lies inside " + above.string() + ", which is in use by another run (" +
                                 holder_of(lock) + "); wait for it to end, or choose an --out outside it.");
      }
    }
    if (above == above.root_path()) break;
  }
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
  refuse_inside_held_folder(dir);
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
    throw std::runtime_error(dir.string() + " is in use by another run (" + holder_of(lock) +
                             "); wait for it to end, or choose another --out.");
  }
  // Who holds it, for the message another run gets; the lock itself is the flock.
  const std::string holder = "pid " + std::to_string(::getpid()) + ": " + command + "\n";
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, holder.data(), holder.size(), 0) < 0) {
    // Informational only: the lock holds without it.
  }
  if (!fs::exists(dir / kMarkFile, ec)) write_file_atomically(dir / kMarkFile, "written by diefill\n");
  held_path_ = absolute_path(dir);
  const std::lock_guard<std::mutex> guard(held_mutex);
  held_here().insert(held_path_);
}

OutputFolder::~OutputFolder() {
  {
    const std::lock_guard<std::mutex> guard(held_mutex);
    held_here().erase(held_path_);
  }
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

}  // namespace diefill::io
