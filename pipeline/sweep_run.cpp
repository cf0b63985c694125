#include "pipeline/json_file.hpp"
#include "pipeline/sweep_run.hpp"

#include <fmt/format.h>

#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/atomic_write.hpp"
#include "io/stop_request.hpp"
#include "pipeline/process_pool.hpp"
#include "pipeline/shell.hpp"

namespace diefill::pipeline {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;  // keys in the order written

namespace {


std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

std::string now_text() {
  const std::time_t t = std::time(nullptr);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", std::localtime(&t));
  return buffer;
}

const char* why_again(PointStatus before, bool force) {
  if (force) return "--force";
  switch (before) {
    case PointStatus::stale:
      return "its earlier result was for another version of the study";
    case PointStatus::failed:
      return "it failed earlier";
    case PointStatus::unfinished:
      return "its earlier run did not finish";
    case PointStatus::pending:
    case PointStatus::done:
      return "finished earlier";
  }
  __builtin_unreachable();
}

// The point's command, its study.toml and point.json written first.
ChildCommand start_point(const SweepPlan& s, const SweepPoint& p, const SweepRunOptions& o, const fs::path& exe) {
  const PointStatus before = s.status(p);
  if (before != PointStatus::pending) fmt::print("{} {}: running again ({})\n", p.id, s.describe(p), why_again(before, o.force));
  std::error_code ec;
  fs::create_directories(p.dir, ec);
  const Study study = load_study(s.study_file, p.overrides);
  const Json previous = read_json_file(io::SweepLayout::point_attempt(p.dir));
  // A DEM run killed midway goes on from its checkpoint when it is the same study.
  const bool resume = s.mode == SweepMode::dem && !o.force && previous.is_object() &&
                      previous.value("study_text", "") == study.text && fs::exists(p.dir / "dem" / "checkpoint.h5");
  fs::remove(io::SweepLayout::point_done(p.dir), ec);
  std::vector<std::string> argv{exe.string(), keyword(s.mode), s.study_file.string()};
  for (const Override& kv : p.overrides) argv.insert(argv.end(), {"--set", kv.key + "=" + kv.value});
  argv.push_back("--quiet");
  if (s.mode == SweepMode::dem) {
    argv.insert(argv.end(), {"--out", (p.dir / "dem").string(), "--threads", std::to_string(o.threads)});
    if (resume) argv.push_back("--resume");
  } else if (o.force) {
    argv.push_back("--force");
  }
  io::write_file_atomically(io::SweepLayout::point_study(p.dir), p.resolved);
  io::write_file_atomically(io::SweepLayout::point_attempt(p.dir), Json{{"id", p.id},
                                                                         {"mode", keyword(s.mode)},
                                                                         {"overrides", overrides_json(p)},
                                                                         {"started", now_text()},
                                                                         {"resumed", resume},
                                                                         {"study_text", study.text}}
                                                                            .dump(2) +
                                                                        "\n");
  std::string command;
  for (const std::string& a : argv) {
    if (!command.empty()) command += ' ';
    command += shell_word(a);
  }
  {
    std::ofstream log(io::SweepLayout::point_log(p.dir), std::ios::app);
    log << "== " << now_text() << (resume ? " resumed: " : " started: ") << command << "\n";
  }
  return {argv, p.dir, io::SweepLayout::point_log(p.dir)};
}

}  // namespace

SweepRunCounts run_sweep_points(const SweepPlan& s, const std::vector<const SweepPoint*>& selected,
                                const SweepRunOptions& o) {
  const fs::path exe = self_executable();
  SweepRunCounts counts;
  std::vector<const SweepPoint*> queue;
  for (const SweepPoint* p : selected) {
    if (!o.force && s.status(*p) == PointStatus::done) {
      fmt::print("{} {}: finished earlier, skipped\n", p->id, s.describe(*p));
      ++counts.skipped;
    } else {
      queue.push_back(p);
    }
  }
  std::size_t finished = 0;
  const auto ended = [&](std::size_t task, const ChildEnd& end) {
    const SweepPoint& p = *queue[task];
    ++finished;
    Json attempt = read_json_file(io::SweepLayout::point_attempt(p.dir));
    if (!attempt.is_object()) attempt = Json::object();
    attempt["exit"] = end.exit;
    attempt["seconds"] = end.seconds;
    const bool stopping = io::stop_requested() != 0;
    if (end.exit == 0) {
      io::write_file_atomically(io::SweepLayout::point_attempt(p.dir), attempt.dump(2) + "\n");
      // The done marker last, atomically: the point counts as finished only once it is there.
      io::write_file_atomically(io::SweepLayout::point_done(p.dir), Json{{"id", p.id},
                                                                          {"mode", keyword(s.mode)},
                                                                          {"overrides", overrides_json(p)},
                                                                          {"finished", now_text()},
                                                                          {"seconds", end.seconds},
                                                                          {"study", p.resolved}}
                                                                             .dump(2) +
                                                                         "\n");
      ++counts.ran;
      fmt::print("[{}/{}] {} {}: done in {:.1f} s\n", finished, queue.size(), p.id, s.describe(p), end.seconds);
    } else {
      // An interrupted point keeps no exit: it is unfinished, and a DEM run resumes.
      if (!stopping) io::write_file_atomically(io::SweepLayout::point_attempt(p.dir), attempt.dump(2) + "\n");
      counts.failed.push_back(p.id);
      fmt::print("[{}/{}] {} {}: {} (exit {}) after {:.1f} s: {}\n    log: {}\n", finished, queue.size(), p.id,
                 s.describe(p), stopping ? "interrupted" : "FAILED", end.exit, end.seconds,
                 last_line(io::SweepLayout::point_log(p.dir)), io::SweepLayout::point_log(p.dir).string());
    }
    std::fflush(stdout);
  };
  counts.stop_signal = run_processes(
      queue.size(), o.jobs, [&](std::size_t task) { return start_point(s, *queue[task], o, exe); }, ended);
  return counts;
}

}  // namespace diefill::pipeline
