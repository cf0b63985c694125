#include "cfd_cases/runner.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "cfd_cases/mesh_check.hpp"
#include "cfd_cases/resources.hpp"
#include "cfd_cases/snappy_mesh.hpp"
#include "cfd_cases/start_refit.hpp"
#include "io/atomic_write.hpp"
#include "io/duration_text.hpp"
#include "io/stop_request.hpp"

namespace diefill::cfd {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::optional<double> number_after(const std::string& text, const std::string& key) {
  const size_t at = text.find(key);
  if (at == std::string::npos) return std::nullopt;
  const char* begin = text.c_str() + at + key.size();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin) return std::nullopt;
  return v;
}

bool has_nan(const std::string& line) {
  // OpenFOAM prints non-finite values as nan, -nan or inf.
  for (const char* word : {" nan", "-nan", " inf", "(nan", "(inf"}) {
    if (line.find(word) != std::string::npos) return true;
  }
  return false;
}

// The lines of a log that say why a tool failed, and the cause in words.
struct Diagnosis {
  std::string cause;
  std::vector<std::string> excerpt;
};

Diagnosis diagnose(const std::string& log) {
  const std::vector<std::string> lines = lines_of(log);
  Diagnosis d;
  auto take_from = [&](size_t first, size_t count) {
    for (size_t i = first; i < lines.size() && i < first + count; ++i) d.excerpt.push_back(lines[i]);
  };
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find("FOAM FATAL") != std::string::npos) {
      d.cause = lines[i].find("IO ERROR") != std::string::npos ? "FOAM FATAL IO ERROR" : "FOAM FATAL ERROR";
      // The error's own lines, up to "FOAM exiting" or 20 lines.
      size_t end = i;
      while (end < lines.size() && end < i + 20 && lines[end].find("FOAM exiting") == std::string::npos) ++end;
      take_from(i, end - i + 1);
      return d;
    }
  }
  // A crash: OpenFOAM's signal handler prints the stack, "#0  Foam::error::printStack".
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("#0 ", 0) != 0) continue;
    const std::string frames = i + 1 < lines.size() ? lines[i + 1] : "";
    if (frames.find("sigFpe") != std::string::npos) d.cause = "the tool crashed (floating point exception)";
    else if (frames.find("sigSegv") != std::string::npos) d.cause = "the tool crashed (segmentation fault)";
    else d.cause = "the tool crashed";
    // What it was doing just before, then the stack's first frames.
    take_from(i >= 10 ? i - 10 : 0, (i >= 10 ? 10 : i) + 4);
    return d;
  }
  // Nothing recognised: the last lines.
  size_t shown = 0;
  for (size_t i = lines.size(); i-- > 0 && shown < 15;) {
    if (!lines[i].empty()) ++shown;
    if (shown == 15 || i == 0) {
      take_from(i, lines.size() - i);
      break;
    }
  }
  return d;
}

std::string status_text(int status) {
  if (WIFEXITED(status)) return fmt::format("exit status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return "stopped";
}

// A tool stopped by SIGINT or SIGTERM (Ctrl-C reaches the whole process group) was
// interrupted, not failed: throws CfdInterrupted.
void refuse_interrupted(const fs::path& case_dir, const std::string& tool, int status) {
  const bool by_signal = WIFSIGNALED(status) && (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM);
  if (by_signal || (WIFEXITED(status) && WEXITSTATUS(status) == 130)) {
    throw CfdInterrupted(fmt::format("{} in {} was interrupted ({}).", tool, case_dir.string(), status_text(status)));
  }
}

// A stop was asked for (SIGINT or SIGTERM while a command holds io::StopRequests):
// throws CfdInterrupted before `tool` starts, or once it has been stopped.
void refuse_stop_request(const CaseInfo& info, const std::string& tool) {
  if (const int signal = io::stop_requested()) {
    throw CfdInterrupted(fmt::format("{} in {} was stopped by {}.", tool, info.dir.string(), strsignal(signal)));
  }
}

[[noreturn]] void fail(const fs::path& case_dir, const std::string& tool, const std::string& log_name,
                       const std::string& how, const std::string& cause_hint) {
  const fs::path log = case_dir / ("log." + log_name);
  const Diagnosis d = diagnose(read_text(log));
  std::string cause = cause_hint.empty() ? d.cause : cause_hint + (d.cause.empty() ? "" : "; then " + d.cause);
  std::string message = fmt::format("{} failed in {} ({}){}{}.", tool, case_dir.string(), how,
                                    cause.empty() ? "" : ": ", cause);
  if (!d.excerpt.empty()) message += "\n  | " + fmt::format("{}", fmt::join(d.excerpt, "\n  | "));
  message += fmt::format("\nFull log: {}", log.string());
  throw CfdRunError(message);
}

// Starts `command` in `case_dir` under bash with OpenFOAM's environment,
// stdout and stderr to `log`. The command line is passed as arguments, never
// re-parsed by the shell.
pid_t spawn(const fs::path& case_dir, const std::vector<std::string>& command, const fs::path& log) {
  const std::string script =
      fmt::format("set +u; . '{}' >/dev/null 2>&1; exec \"$@\"", openfoam_bashrc().string());
  std::vector<std::string> args{"bash", "-c", script, "bash"};
  args.insert(args.end(), command.begin(), command.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  // Absolute paths: the child changes into the case before it opens the log.
  const fs::path dir = fs::absolute(case_dir), log_file = fs::absolute(log);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw CfdRunError(fmt::format("cannot start {}: fork failed: {}.", command.front(), std::strerror(errno)));
  if (pid == 0) {
    // The solver ends with diefill, even when diefill is killed (SIGKILL): else it
    // would go on writing into a case that the next run claims. Kept across
    // exec; mpirun passes the SIGTERM on to its ranks.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(125);  // diefill ended before the line above
    // Only async-signal-safe calls from here to exec: the study runs cases from several threads.
    if (chdir(dir.c_str()) != 0) _exit(126);
    const int out = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0) _exit(126);
    dup2(out, STDOUT_FILENO);
    dup2(out, STDERR_FILENO);
    // No descriptor of diefill's (other cases' logs, HDF5 files of other threads) lives on in the solver.
    close_range(3, ~0U, 0);
    execv("/bin/bash", argv.data());
    _exit(127);
  }
  return pid;
}

void stop(pid_t pid) {
  kill(pid, SIGTERM);  // mpirun passes it on to the ranks
  for (int i = 0; i < 50; ++i) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
}

// The solver's time left to its end time at its pace so far; "sooner" where the
// case stops at rest (runTimeControl); no number before its first steps.
std::string solver_time_left(const CaseInfo& info, const SolverProgress& p, double elapsed) {
  if (p.steps < 10 || elapsed < 1.0 || !(p.time > 0.0)) return "measuring pace";
  const double seconds = std::max(0.0, info.end_time - p.time) * elapsed / p.time;
  const std::string left = (seconds < 1.0 ? "" : "about ") + io::duration_text(seconds);
  return info.stop_at_rest ? left + ", sooner if it comes to rest" : left;
}

// The sign of a failing run in the solver's progress, or "".
std::string blow_up_cause(const SolverProgress& p, const RunOptions& options, double end_time) {
  if (p.not_a_number) return fmt::format("residual blow-up: a residual or Courant number is not a number at t = {} s", p.time);
  if (p.courant_max > options.courant_blow_up) {
    return fmt::format("Courant number blow-up: max Courant {:.3g} > {} at t = {} s{}", p.courant_max,
                       options.courant_blow_up, p.time, p.delta_t > 0.0 ? fmt::format(" (deltaT = {} s)", p.delta_t) : "");
  }
  if (p.steps > 10 && p.delta_t > 0.0 && p.delta_t < options.collapse_fraction * end_time) {
    return fmt::format("time step collapse: deltaT = {:.3g} s at t = {} s, below {:.3g} s", p.delta_t, p.time,
                       options.collapse_fraction * end_time);
  }
  return "";
}

}  // namespace

fs::path openfoam_bashrc() {
  if (const char* env = std::getenv("DIEFILL_OPENFOAM_BASHRC"); env && *env) return env;
  return "/usr/share/openfoam/etc/bashrc";
}

bool openfoam_available() { return fs::is_regular_file(openfoam_bashrc()); }

void SolverLogParser::feed(const std::string& chunk) {
  partial_ += chunk;
  size_t start = 0;
  for (size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1) {
    line(partial_.substr(start, nl - start));
  }
  partial_.erase(0, start);
}

void SolverLogParser::line(const std::string& text) {
  // "Time = 0.0123" opens each step; "deltaT = ..." and "Courant Number mean: a max: b" precede it.
  if (text.rfind("Time = ", 0) == 0) {
    if (auto t = number_after(text, "Time = ")) {
      progress_.time = *t;
      ++progress_.steps;
    }
  } else if (text.rfind("deltaT = ", 0) == 0) {
    if (auto dt = number_after(text, "deltaT = ")) progress_.delta_t = *dt;
  } else if (text.rfind("Courant Number mean:", 0) == 0) {  // not "Interface Courant Number"
    if (auto co = number_after(text, "max: ")) progress_.courant_max = *co;
    if (has_nan(text)) progress_.not_a_number = true;
  } else if (text.find("Initial residual") != std::string::npos && has_nan(text)) {
    progress_.not_a_number = true;
  } else if (text == "End") {
    progress_.ended = true;
  }
}

std::vector<std::string> time_folders(const fs::path& case_dir) {
  std::vector<std::pair<double, std::string>> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(case_dir, ec)) {
    if (!entry.is_directory()) continue;
    const std::string name = entry.path().filename().string();
    char* end = nullptr;
    const double t = std::strtod(name.c_str(), &end);
    if (end != name.c_str() && *end == '\0') found.emplace_back(t, name);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> names;
  for (auto& [t, name] : found) names.push_back(name);
  return names;
}

double run_tool(const fs::path& case_dir, const std::vector<std::string>& command, const std::string& log_name) {
  const Clock::time_point start = Clock::now();
  const pid_t pid = spawn(case_dir, command, case_dir / ("log." + log_name));
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    refuse_interrupted(case_dir, command.front(), status);
    fail(case_dir, command.front(), log_name, status_text(status), "");
  }
  return seconds_since(start);
}

namespace {

// Runs the solver (or mpirun), reading its log as it grows.
double run_solver(const CaseInfo& info, const std::vector<std::string>& command, const RunOptions& options,
                  SolverProgress& progress) {
  const fs::path log = info.dir / ("log." + info.solver);
  const Clock::time_point start = Clock::now();
  const bool terminal = isatty(STDERR_FILENO);
  auto report = options.on_progress ? options.on_progress : [terminal](const std::string& line) {
    if (terminal) {
      fmt::print(stderr, "\r{}\x1b[K", line);
    } else {
      fmt::print(stderr, "{}\n", line);
    }
  };
  const pid_t pid = spawn(info.dir, command, log);
  SolverLogParser parser;
  std::ifstream reader;
  double last_report = -1e9;
  std::string stop_cause;
  int status = 0;
  for (;;) {
    const bool exited = waitpid(pid, &status, WNOHANG) == pid;
    if (!reader.is_open()) reader.open(log, std::ios::binary);
    if (reader.is_open()) {
      char buffer[65536];
      reader.clear();
      while (reader.read(buffer, sizeof buffer) || reader.gcount() > 0) {
        parser.feed(std::string(buffer, static_cast<size_t>(reader.gcount())));
        if (reader.gcount() < static_cast<std::streamsize>(sizeof buffer)) break;
      }
    }
    const SolverProgress& p = parser.progress();
    const double elapsed = seconds_since(start);
    if (!exited && io::stop_requested()) {  // SIGTERM to diefill alone, or Ctrl-C the solver outlived
      stop(pid);
      if (!options.quiet && terminal && !options.on_progress) fmt::print(stderr, "\n");
      progress = p;
      refuse_stop_request(info, info.solver);
    }
    if (!exited) {
      stop_cause = blow_up_cause(p, options, info.end_time);
      if (!stop_cause.empty()) {
        stop(pid);
        if (!options.quiet && terminal && !options.on_progress) fmt::print(stderr, "\n");
        progress = p;
        fail(info.dir, info.solver, info.solver, "stopped by diefill", stop_cause);
      }
    }
    if (!options.quiet && (exited || elapsed - last_report >= (terminal ? 0.5 : 10.0))) {
      last_report = elapsed;
      const double rate = p.time / std::max(elapsed, 1e-9);
      report(fmt::format("{} {}: t = {:.4g} of {:.4g} s ({:.0f}%), {} steps, {:.3g} s simulated per s, left {}",
                         info.model, info.solver, p.time, info.end_time, 100.0 * p.time / info.end_time, p.steps,
                         rate, exited ? "none: the solver has ended" : solver_time_left(info, p, elapsed)));
    }
    if (exited) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (!options.quiet && terminal && !options.on_progress) fmt::print(stderr, "\n");
  progress = parser.progress();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    refuse_interrupted(info.dir, info.solver, status);
    // A blow-up the watch missed (the solver died between two looks) still names its cause.
    std::string hint = blow_up_cause(progress, options, info.end_time);
    if (hint.empty() && progress.steps > 0) {
      hint = fmt::format("last step at t = {} s, max Courant {:.3g}", progress.time, progress.courant_max);
    }
    fail(info.dir, info.solver, info.solver, status_text(status), hint);
  }
  return seconds_since(start);
}

void copy_folder(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::remove_all(to, ec);
  fs::copy(from, to, fs::copy_options::recursive, ec);
  if (ec) throw CfdRunError(fmt::format("cannot copy {} to {}: {}.", from.string(), to.string(), ec.message()));
}

}  // namespace

namespace {

// The start column of a snapped case refitted on the mesh's cells, what was
// done written to log.startFill (start_refit.hpp). Cases written before the
// record existed are left as they are.
void refit_snapped_start(const CaseInfo& info) {
  std::ifstream in(info.dir / "diefill-case.json");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) {
    throw CfdRunError(fmt::format("{}: diefill-case.json cannot be read; write the case again (`diefill cfd`).",
                                  info.dir.string()));
  }
  if (!j.contains("start_fill")) return;
  try {
    const StartRefit refit = refit_start_fill(info.dir, info.thickness, j["start_fill"]);
    io::write_file_atomically(info.dir / "log.startFill", refit.message + "\n");
    // Not refitted and not as planned: the case starts with another mass than the DEM's.
    if (!refit.changed && std::abs(refit.solid_area_before / refit.planned_solid_area - 1.0) > 1e-9) {
      std::fprintf(stderr, "diefill: warning: %s: %s\n", info.dir.string().c_str(), refit.message.c_str());
    }
  } catch (const std::exception& e) {
    throw CfdRunError(fmt::format("cannot refit the start fill of {} on its snapped mesh: {}", info.dir.string(), e.what()));
  }
}

}  // namespace

RunSummary run_case(const CaseInfo& info, const RunOptions& options) {
  // Before blockMesh: a case too big for the machine is refused, not swapped or killed midway.
  check_case_memory(info.cells, info.processors, fmt::format("the {} case in {}", info.model, info.dir.string()));
  if (!openfoam_available()) {
    throw CfdRunError(fmt::format("OpenFOAM is not installed ({} is missing): install Debian's openfoam package "
                                  "(scripts/install-deps), or set DIEFILL_OPENFOAM_BASHRC; the case is written in {} "
                                  "and runs with ./Allrun.",
                                  openfoam_bashrc().string(), info.dir.string()));
  }
  RunSummary summary;
  const Clock::time_point start = Clock::now();
  auto step = [&](const std::vector<std::string>& command, const std::string& log_name) {
    refuse_stop_request(info, command.front());
    summary.tools.push_back({log_name, run_tool(info.dir, command, log_name)});
  };
  // A die with slanted edges: blockMesh makes the background box (snappy_mesh.hpp);
  // the case's files decide, as its Allrun does.
  const bool snapped = fs::exists(info.dir / "system" / "snappyHexMeshDict");
  if (snapped && info.processors > 1) {
    // decomposePar's slabs keep the cells' order but not the even numbers the
    // skewed cells need (snappy_mesh.hpp): the run would diverge.
    throw CfdRunError(fmt::format("the {} case in {} is a snapped mesh (a die with slanted edges), which runs serially "
                                  "only: Debian's OpenFOAM v1912 needs its skewed cells on even numbers, which "
                                  "decomposePar does not keep (docs/cfd-models.md, \"The mesh\"); run it without --np.",
                                  info.model, info.dir.string()));
  }
  step({"blockMesh"}, "blockMesh");
  if (snapped) {
    step({"snappyHexMesh", "-overwrite"}, "snappyHexMesh");
    step({"extrudeMesh"}, "extrudeMesh");
    for (const char* stale : kSnappyRefinementFiles) fs::remove(info.dir / "constant" / "polyMesh" / stale);
    step({"createPatch", "-overwrite"}, "createPatch");
    // The cells snapping skewed on even numbers: Debian's v1912 reconstructs the
    // velocity wrongly in odd-numbered skewed cells (snappy_mesh.hpp).
    CellOrder order;
    try {
      order = skewed_cells_on_even_numbers(info.dir / "constant" / "polyMesh");
    } catch (const std::exception& e) {
      throw CfdRunError(fmt::format("cannot order the snapped mesh's cells in {}: {}", info.dir.string(), e.what()));
    }
    io::write_file_atomically(info.dir / "constant" / "cellMap", cell_map_file(order));
    step({"renumberMesh", "-overwrite", "-dict", "system/renumberMeshDict"}, "renumberMesh");
  }
  step({"checkMesh"}, "checkMesh");
  // checkMesh exits 0 even when a check fails: its summary line decides.
  const std::string check = read_text(info.dir / "log.checkMesh");
  if (!mesh_ok(check)) {
    const std::vector<std::string> failed = failed_mesh_checks(check);
    throw CfdRunError(fmt::format("checkMesh failed in {} (no \"Mesh OK.\"): the mesh {} made failed {}:\n  | {}\nFull log: {}",
                                  info.dir.string(), snapped ? "snappyHexMesh" : "blockMesh",
                                  failed.empty() ? "a check" : "these checks",
                                  failed.empty() ? "(no check marked ***; see the log)" : fmt::format("{}", fmt::join(failed, "\n  | ")),
                                  (info.dir / "log.checkMesh").string()));
  }
  copy_folder(info.dir / "0.orig", info.dir / "0");  // the tutorials' restore0Dir
  // 0/C and 0/V first: a snapped mesh's start fill is refitted on its cells before setFields.
  step({"postProcess", "-funcs", "(writeCellCentres writeCellVolumes)", "-time", "0"}, "postProcess");
  if (snapped) refit_snapped_start(info);
  step({"setFields"}, "setFields");

  SolverProgress progress;
  refuse_stop_request(info, info.solver);
  if (info.processors > 1) {
    step({"decomposePar", "-force"}, "decomposePar");
    const double t = run_solver(info,
                                {"mpirun", "--allow-run-as-root", "--oversubscribe", "-np",
                                 std::to_string(info.processors), info.solver, "-parallel"},
                                options, progress);
    summary.tools.push_back({info.solver, t});
    summary.solver_wall_seconds = t;
    step({"reconstructPar"}, "reconstructPar");
  } else {
    const double t = run_solver(info, {info.solver}, options, progress);
    summary.tools.push_back({info.solver, t});
    summary.solver_wall_seconds = t;
  }
  summary.solver = progress;
  const std::vector<std::string> times = time_folders(info.dir);
  summary.last_time = times.empty() ? "" : times.back();
  summary.wall_seconds = seconds_since(start);
  return summary;
}

}  // namespace diefill::cfd
