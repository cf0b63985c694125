// diefill sweep STUDY --set KEY=V1,V2,... [--set ...]: a parameter sweep. The
// Cartesian product of the value lists, each point a separate study run in its
// own folder (out/sweeps/STUDY/pNNN/) by a child process of this same diefill
// (`diefill dem` with --dem-only, else `diefill study`), N at a time. Every
// point is validated before anything runs. A point whose done marker holds
// its resolved study (and the same mode) is not run again; a failed or killed
// one is. Every point's metrics go into one table, sweep.csv, and the first
// swept key is plotted against a metric by scripts/plot_sweep.py, which also
// fits the fill-ratio law delta = (v_c / v)^n when the key is a speed.
// --emit-slurm writes the same sweep as a Slurm job array instead.

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/data_dir.hpp"
#include "geometry/study_file.hpp"
#include "io/atomic_write.hpp"

namespace diefill::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;  // keys in the order written

struct SweepOptions {
  std::string file;
  std::vector<std::string> assignments;
  std::string out;
  int jobs = 1;
  int threads = 1;
  bool dem_only = false;
  bool force = false;
  bool collect_only = false;
  bool no_plot = false;
  std::string point;  // run this one point only (a Slurm array task)
  std::string emit_slurm;
  std::string metric;
};

// One --set: a key and its values (one value: a fixed override).
struct Axis {
  std::string key;
  std::vector<std::string> values;
};

struct Point {
  std::string id;                   // p000, p001, ...
  std::vector<std::string> values;  // one per axis
  std::vector<Override> overrides;  // every --set, in the order given
  std::string resolved;             // the resolved study (to_toml): the done marker's key
  fs::path dir;
};

enum class Status { pending, unfinished, failed, stale, done };

const char* to_string(Status s) {
  switch (s) {
    case Status::pending:
      return "pending";
    case Status::unfinished:
      return "unfinished";
    case Status::failed:
      return "failed";
    case Status::stale:
      return "stale";
    case Status::done:
      return "done";
  }
  return "?";
}

// The values of one --set, split on commas outside brackets, braces and
// quotes: "0.1,0.2" is two values, "[1, 2],[3, 4]" two arrays.
std::vector<std::string> split_values(const std::string& key, const std::string& list) {
  std::vector<std::string> values;
  std::string current;
  int depth = 0;
  char quote = 0;
  auto push = [&] {
    const auto b = current.find_first_not_of(" \t");
    const auto e = current.find_last_not_of(" \t");
    if (b == std::string::npos) {
      throw std::runtime_error(
          fmt::format("--set {}={}: value {} of the list is empty; separate values by single commas, "
                      "as in --set {}=0.1,0.2.",
                      key, list, values.size() + 1, key));
    }
    values.push_back(current.substr(b, e - b + 1));
    current.clear();
  };
  for (const char c : list) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{' || c == '(') {
      ++depth;
    } else if (c == ']' || c == '}' || c == ')') {
      --depth;
    } else if (c == ',' && depth == 0) {
      push();
      continue;
    }
    current += c;
  }
  push();
  return values;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Json read_json(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return nullptr;
  return Json::parse(read_text(p), nullptr, false);  // discarded (null-like) when invalid
}

std::string describe(const std::vector<Axis>& axes, const Point& p) {
  std::vector<std::string> parts;
  for (size_t k = 0; k < axes.size(); ++k) {
    if (axes[k].values.size() > 1) parts.push_back(axes[k].key + "=" + p.values[k]);
  }
  return fmt::format("{}", fmt::join(parts, " "));
}

// --- the points ----------------------------------------------------------

struct Sweep {
  fs::path study_file;  // absolute
  std::string name;     // the study's name (of the first point)
  std::vector<Axis> axes;
  std::vector<Point> points;
  fs::path dir;      // the sweep folder
  std::string mode;  // "dem" or "study"
};

Sweep make_sweep(const SweepOptions& o) {
  Sweep s;
  s.study_file = fs::absolute(o.file);
  s.mode = o.dem_only ? "dem" : "study";
  for (const std::string& a : o.assignments) {
    const Override kv = Override::parse(a);
    for (const Axis& axis : s.axes) {
      if (axis.key == kv.key) {
        throw std::runtime_error(fmt::format(
            "--set {} is given twice; give all of its values in one list, as in --set {}=V1,V2.", kv.key, kv.key));
      }
    }
    s.axes.push_back({kv.key, split_values(kv.key, kv.value)});
  }
  size_t count = 1;
  bool swept = false;
  for (const Axis& axis : s.axes) {
    count *= axis.values.size();
    swept = swept || axis.values.size() > 1;
  }
  if (!swept) {
    throw std::runtime_error(
        "a sweep needs at least one --set KEY=V1,V2,... with two or more values, as in "
        "diefill sweep STUDY --set powder.friction=0.1,0.2,0.3 (a single value is a fixed override).");
  }
  if (count > 100000)
    throw std::runtime_error(fmt::format("the sweep has {} points; split it into sweeps of at most 100000.", count));
  const int width = std::max<int>(3, static_cast<int>(std::to_string(count - 1).size()));
  for (size_t index = 0; index < count; ++index) {
    Point p;
    p.id = fmt::format("p{:0{}d}", index, width);
    size_t rest = index;
    p.values.resize(s.axes.size());
    for (size_t k = s.axes.size(); k-- > 0;) {  // the first key varies slowest
      p.values[k] = s.axes[k].values[rest % s.axes[k].values.size()];
      rest /= s.axes[k].values.size();
    }
    for (size_t k = 0; k < s.axes.size(); ++k) p.overrides.push_back({s.axes[k].key, p.values[k]});
    s.points.push_back(std::move(p));
  }
  // Every point loads through the same loader as `diefill check`, before anything runs.
  for (Point& p : s.points) {
    Study study;
    try {
      study = load_study(s.study_file, p.overrides);
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("point {} of the sweep ({}) is not a valid study, so nothing was run: {}",
                                           p.id, describe(s.axes, p), e.what()));
    }
    if (s.name.empty()) s.name = study.name;
    p.resolved = to_toml(study);
  }
  s.dir = o.out.empty() ? fs::path("out") / "sweeps" / s.name : fs::path(o.out);
  s.dir = fs::absolute(s.dir);
  for (Point& p : s.points) p.dir = s.dir / p.id;
  return s;
}

void prepare_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path probe = dir / ".write-test";
  try {
    if (ec) throw std::runtime_error(ec.message());
    io::write_file_atomically(probe, "");
  } catch (const std::exception& e) {
    throw std::runtime_error(
        fmt::format("cannot write the sweep folder {} ({}); give another with --out.", dir.string(), e.what()));
  }
  fs::remove(probe, ec);
}

void write_points_csv(const Sweep& s) {
  std::string csv = "point";
  for (const Axis& a : s.axes) csv.append(",").append(csv_field(a.key));
  csv += "\n";
  for (const Point& p : s.points) {
    csv += p.id;
    for (const std::string& v : p.values) csv.append(",").append(csv_field(v));
    csv += "\n";
  }
  io::write_file_atomically(s.dir / "points.csv", csv);
}

Json overrides_json(const Point& p) {
  Json o = Json::object();
  for (const Override& kv : p.overrides) o[kv.key] = kv.value;
  return o;
}

// --- done markers ----------------------------------------------------------

Status status_of(const Sweep& s, const Point& p) {
  const Json done = read_json(p.dir / "done.json");
  if (done.is_object()) {
    return done.value("mode", "") == s.mode && done.value("study", "") == p.resolved ? Status::done : Status::stale;
  }
  const Json attempt = read_json(p.dir / "point.json");
  if (!attempt.is_object()) return Status::pending;
  return attempt.contains("exit") ? Status::failed : Status::unfinished;
}

// Where the point's study writes: the point folder itself for `diefill dem`
// (dem/ in it), out/STUDY/ inside it for `diefill study` (run from there).
fs::path result_dir(const Sweep& s, const Point& p) { return s.mode == "dem" ? p.dir : p.dir / "out" / s.name; }

// --- running ---------------------------------------------------------------

volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_sweep_signal(int signal) { stop_signal = signal; }

class SignalGuard {
 public:
  SignalGuard() {
    struct sigaction a {};
    a.sa_handler = on_sweep_signal;
    sigemptyset(&a.sa_mask);
    a.sa_flags = 0;  // no SA_RESTART: waitpid returns on a signal
    sigaction(SIGINT, &a, &int_);
    sigaction(SIGTERM, &a, &term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &int_, nullptr);
    sigaction(SIGTERM, &term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction int_ {
  }, term_{};
};

fs::path self_executable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the diefill executable (/proc/self/exe): " + ec.message() + ".");
  return exe;
}

// Starts `argv` in `cwd` with stdout and stderr appended to `log`.
pid_t spawn(const std::vector<std::string>& argv, const fs::path& cwd, const fs::path& log) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write the point's log " + log.string() + ".");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) {
    ::close(fd);
    throw std::runtime_error("cannot start a process for the sweep (fork failed); lower --jobs.");
  }
  if (pid == 0) {
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, 0);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    if (::chdir(cwd.c_str()) != 0) _exit(126);
    ::execv(args[0], args.data());
    _exit(127);
  }
  ::close(fd);
  return pid;
}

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

struct Running {
  const Point* point;
  Clock::time_point start;
};

struct RunCounts {
  int ran = 0, skipped = 0;
  std::vector<std::string> failed;
};

RunCounts run_points(const Sweep& s, const SweepOptions& o, const std::vector<const Point*>& selected) {
  const fs::path exe = self_executable();
  RunCounts counts;
  std::vector<const Point*> queue;
  for (const Point* p : selected) {
    if (!o.force && status_of(s, *p) == Status::done) {
      fmt::print("{} {}: finished earlier, skipped\n", p->id, describe(s.axes, *p));
      ++counts.skipped;
    } else {
      queue.push_back(p);
    }
  }
  const size_t total = queue.size();
  size_t finished = 0, next = 0;
  std::map<pid_t, Running> running;
  SignalGuard guard;
  stop_signal = 0;

  auto start = [&](const Point& p) {
    const Status before = status_of(s, p);
    if (before != Status::pending) {
      fmt::print("{} {}: running again ({})\n", p.id, describe(s.axes, p),
                 o.force                        ? "--force"
                 : before == Status::stale      ? "its earlier result was for another version of the study"
                 : before == Status::failed     ? "it failed earlier"
                 : before == Status::unfinished ? "its earlier run did not finish"
                                                : "finished earlier");
    }
    std::error_code ec;
    fs::create_directories(p.dir, ec);
    const Study study = load_study(s.study_file, p.overrides);
    const Json previous = read_json(p.dir / "point.json");
    // A DEM run killed midway goes on from its checkpoint when it is the same study.
    const bool resume = s.mode == "dem" && !o.force && previous.is_object() &&
                        previous.value("study_text", "") == study.text && fs::exists(p.dir / "dem" / "checkpoint.h5");
    fs::remove(p.dir / "done.json", ec);
    std::vector<std::string> argv{exe.string(), s.mode, s.study_file.string()};
    for (const Override& kv : p.overrides) argv.insert(argv.end(), {"--set", kv.key + "=" + kv.value});
    argv.push_back("--quiet");
    if (s.mode == "dem") {
      argv.insert(argv.end(), {"--out", (p.dir / "dem").string(), "--threads", std::to_string(o.threads)});
      if (resume) argv.push_back("--resume");
    } else if (o.force) {
      argv.push_back("--force");
    }
    io::write_file_atomically(p.dir / "study.toml", p.resolved);
    io::write_file_atomically(p.dir / "point.json", Json{{"id", p.id},
                                                         {"mode", s.mode},
                                                         {"overrides", overrides_json(p)},
                                                         {"started", now_text()},
                                                         {"resumed", resume},
                                                         {"study_text", study.text}}
                                                            .dump(2) +
                                                        "\n");
    std::string command;
    for (const std::string& a : argv) command += (command.empty() ? "" : " ") + shell_quote(a);
    {
      std::ofstream log(p.dir / "log.txt", std::ios::app);
      log << "== " << now_text() << (resume ? " resumed: " : " started: ") << command << "\n";
    }
    const pid_t pid = spawn(argv, p.dir, p.dir / "log.txt");
    running[pid] = {&p, Clock::now()};
  };

  auto finish = [&](const Running& r, int wait_status) {
    const Point& p = *r.point;
    const double seconds = std::chrono::duration<double>(Clock::now() - r.start).count();
    const int code = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
    ++finished;
    Json attempt = read_json(p.dir / "point.json");
    if (!attempt.is_object()) attempt = Json::object();
    attempt["exit"] = code;
    attempt["seconds"] = seconds;
    if (code == 0) {
      io::write_file_atomically(p.dir / "point.json", attempt.dump(2) + "\n");
      // The done marker last, atomically: the point counts as finished only once it is there.
      io::write_file_atomically(p.dir / "done.json", Json{{"id", p.id},
                                                          {"mode", s.mode},
                                                          {"overrides", overrides_json(p)},
                                                          {"finished", now_text()},
                                                          {"seconds", seconds},
                                                          {"study", p.resolved}}
                                                             .dump(2) +
                                                         "\n");
      ++counts.ran;
      fmt::print("[{}/{}] {} {}: done in {:.1f} s\n", finished, total, p.id, describe(s.axes, p), seconds);
    } else {
      if (!stop_signal) io::write_file_atomically(p.dir / "point.json", attempt.dump(2) + "\n");
      counts.failed.push_back(p.id);
      fmt::print("[{}/{}] {} {}: {} (exit {}) after {:.1f} s: {}\n    log: {}\n", finished, total, p.id,
                 describe(s.axes, p), stop_signal ? "interrupted" : "FAILED", code, seconds,
                 last_line(p.dir / "log.txt"), (p.dir / "log.txt").string());
    }
    std::fflush(stdout);
  };

  bool forwarded = false;
  while (next < queue.size() || !running.empty()) {
    while (!stop_signal && next < queue.size() && static_cast<int>(running.size()) < o.jobs) start(*queue[next++]);
    if (stop_signal && !forwarded) {
      // Each child stops cleanly (a DEM run writes a checkpoint first) and is rerun next time.
      for (const auto& [pid, r] : running) ::kill(pid, SIGTERM);
      forwarded = true;
      next = queue.size();
    }
    if (running.empty()) break;
    int wait_status = 0;
    const pid_t pid = ::waitpid(-1, &wait_status, 0);
    if (pid < 0) continue;  // EINTR: a signal; forwarded above
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Running r = it->second;
    running.erase(it);
    finish(r, wait_status);
  }
  return counts;
}

// --- collecting --------------------------------------------------------------

using Row = std::vector<std::pair<std::string, std::string>>;  // column, value, in order

void add(Row& row, const std::string& column, const std::string& value) {
  for (auto& [c, v] : row) {
    if (c == column) {
      v = value;
      return;
    }
  }
  row.emplace_back(column, value);
}

std::string number_text(const Json& v) {
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number_unsigned()) return std::to_string(v.get<unsigned long long>());
  return fmt::format("{}", v.get<double>());
}

// Numeric leaves of nested objects as prefix.a.b (arrays are left out: profiles, series).
void flatten(Row& row, const std::string& prefix, const Json& j) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(row, prefix + "." + k, v);
  } else if (j.is_number()) {
    add(row, prefix, number_text(j));
  }
}

// Rows of a CSV with a header (lines starting with '#' skipped).
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& path) {
  std::vector<std::map<std::string, std::string>> rows;
  std::ifstream in(path);
  std::vector<std::string> header;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (size_t k = 0; k < cells.size() && k < header.size(); ++k) row[header[k]] = cells[k];
    rows.push_back(std::move(row));
  }
  return rows;
}

void dem_metrics(Row& row, const fs::path& dem) {
  const Json summary = read_json(dem / "summary.json");
  if (summary.is_object()) {
    for (const auto& [k, v] : summary.items()) {
      if (v.is_number()) add(row, "dem." + k, number_text(v));
    }
    if (summary.contains("end_reason")) add(row, "dem.end_reason", summary.value("end_reason", ""));
  }
  for (const auto& r : read_csv(dem / "regions.csv")) {
    const auto name = r.find("region");
    if (name == r.end()) continue;
    for (const char* column : {"solid_fraction", "empty_fraction", "particles"}) {
      if (r.count(column)) add(row, "dem.region." + name->second + "." + column, r.at(column));
    }
  }
  // The final state in the measurement circles, averaged over them.
  const auto circles = read_csv(dem / "measurements.csv");
  if (!circles.empty()) {
    for (const char* column : {"solid_fraction", "coordination", "mean_pressure"}) {
      double sum = 0.0;
      int n = 0;
      for (const auto& c : circles) {
        if (!c.count(column)) continue;
        try {
          sum += std::stod(c.at(column));
          ++n;
        } catch (const std::exception&) {
        }
      }
      if (n) add(row, fmt::format("dem.{}_mean", column), fmt::format("{}", sum / n));
    }
    add(row, "dem.circles", std::to_string(circles.size()));
  }
}

Row point_metrics(const Sweep& s, const Point& p) {
  Row row;
  const fs::path results = result_dir(s, p);
  dem_metrics(row, results / "dem");
  std::error_code ec;
  // compare/MODEL/metrics.json, and any other *metrics*.json a stage writes
  // (a feed-shoe study's fill ratio, for one), prefixed by their folder.
  std::vector<fs::path> files;
  if (fs::is_directory(results, ec)) {
    for (auto it = fs::recursive_directory_iterator(results, ec); it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      if (ec) break;
      const std::string name = it->path().filename().string();
      if (it->is_directory() &&
          (name == "frames" || name == "vtk" || name == "plots" || name == "report" || name == "cfd")) {
        it.disable_recursion_pending();
        continue;
      }
      if (it->is_regular_file() && name.find("metrics") != std::string::npos && it->path().extension() == ".json") {
        files.push_back(it->path());
      }
    }
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    std::string prefix = fs::relative(f.parent_path(), results, ec).generic_string();
    std::replace(prefix.begin(), prefix.end(), '/', '.');
    if (f.stem() != "metrics") prefix += (prefix == "." ? "" : ".") + f.stem().string();
    if (prefix == ".") prefix = "metrics";
    flatten(row, prefix, read_json(f));
  }
  // fill_ratio: the first metric of that name, wherever it is.
  for (const auto& [column, value] : Row(row)) {
    const std::string tail = "fill_ratio";
    if (column.size() >= tail.size() && column.compare(column.size() - tail.size(), tail.size(), tail) == 0 &&
        (column.size() == tail.size() || column[column.size() - tail.size() - 1] == '.')) {
      row.insert(row.begin(), {"fill_ratio", value});
      break;
    }
  }
  return row;
}

int run_script(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

// sweep.csv, the plot and sweep.json; returns false when the plot failed.
bool collect(const Sweep& s, const SweepOptions& o) {
  std::vector<Status> statuses;
  std::vector<Row> rows;
  std::vector<std::string> columns;
  for (const Point& p : s.points) {
    statuses.push_back(status_of(s, p));
    rows.push_back(statuses.back() == Status::done ? point_metrics(s, p) : Row{});
    for (const auto& [c, v] : rows.back()) {
      if (std::find(columns.begin(), columns.end(), c) == columns.end()) columns.push_back(c);
    }
  }
  // fill_ratio first, then the DEM's, then the rest, each in the order found.
  std::stable_sort(columns.begin(), columns.end(), [](const std::string& a, const std::string& b) {
    auto rank = [](const std::string& c) { return c == "fill_ratio" ? 0 : c.rfind("dem.", 0) == 0 ? 1 : 2; };
    return rank(a) < rank(b);
  });
  std::string csv = "point";
  for (const Axis& a : s.axes) csv.append(",").append(csv_field(a.key));
  csv += ",status";
  for (const std::string& c : columns) csv.append(",").append(csv_field(c));
  csv += "\n";
  Json points = Json::array();
  int done = 0;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const Point& p = s.points[i];
    csv += p.id;
    for (const std::string& v : p.values) csv.append(",").append(csv_field(v));
    csv += std::string(",") + to_string(statuses[i]);
    for (const std::string& c : columns) {
      std::string value;
      for (const auto& [k, v] : rows[i]) {
        if (k == c) value = v;
      }
      csv.append(",").append(csv_field(value));
    }
    csv += "\n";
    done += statuses[i] == Status::done;
    points.push_back(
        {{"id", p.id}, {"dir", p.dir.string()}, {"overrides", overrides_json(p)}, {"status", to_string(statuses[i])}});
  }
  io::write_file_atomically(s.dir / "sweep.csv", csv);

  Json record{
      {"study", s.name},       {"study_file", s.study_file.string()},   {"mode", s.mode},   {"keys", Json::array()},
      {"sets", o.assignments}, {"csv", (s.dir / "sweep.csv").string()}, {"points", points}, {"done", done}};
  for (const Axis& a : s.axes) record["keys"].push_back({{"key", a.key}, {"values", a.values}});
  bool plotted = true;
  std::error_code ec;
  fs::remove(s.dir / "fit.json", ec);
  if (!o.no_plot && done > 0) {
    std::string command =
        "/usr/bin/python3 " + shell_quote((data_dir() / "scripts" / "plot_sweep.py").string()) + " " +
        shell_quote((s.dir / "sweep.csv").string()) + " -o " + shell_quote((s.dir / "plots").string()) +
        " --fit-json " + shell_quote((s.dir / "fit.json").string()) + " --title " + shell_quote(s.name);
    if (!o.metric.empty()) command += " --metric " + shell_quote(o.metric);
    std::fflush(stdout);
    plotted = run_script(command) == 0;
    const Json fit = read_json(s.dir / "fit.json");
    if (fit.is_object()) record["plot"] = fit;
  }
  io::write_file_atomically(s.dir / "sweep.json", record.dump(2) + "\n");
  // The sweep's report page: the points, their metrics, the plot and the fit.
  const std::string report = "/usr/bin/python3 " +
                             shell_quote((data_dir() / "report" / "make_sweep_report.py").string()) +
                             " " + shell_quote(s.dir.string()) + " >/dev/null";
  std::fflush(stdout);
  if (run_script(report) != 0) {
    fmt::print(stderr, "diefill: warning: the sweep's report (report/make_sweep_report.py) failed; see its message above.\n");
  }
  return plotted;
}

// --- Slurm ---------------------------------------------------------------------

void emit_slurm(const Sweep& s, const SweepOptions& o) {
  const fs::path script = fs::absolute(o.emit_slurm);
  std::string args = shell_quote(s.study_file.string());
  for (const std::string& a : o.assignments) args += " --set " + shell_quote(a);
  args += " --out " + shell_quote(s.dir.string());
  if (o.dem_only) args += " --dem-only --threads " + std::to_string(o.threads);
  std::string collect_args = args;
  if (!o.metric.empty()) collect_args += " --metric " + shell_quote(o.metric);
  const std::string cwd = fs::current_path().string();
  std::string text = fmt::format(
      "#!/bin/bash\n"
      "# The sweep of study {name} ({n} points) as a Slurm job array: one point per task.\n"
      "# Written by diefill sweep --emit-slurm. Submit with:  sbatch {script_raw}\n"
      "# Each task runs its point as `diefill sweep ... --point INDEX`, which runs\n"
      "# `diefill {mode}` on the study with that point's overrides (row INDEX, from 0 below the header, of\n"
      "# {out_raw}/points.csv) and writes the point's done marker. Task 0 also submits the\n"
      "# collect step, `diefill sweep ... --collect-only`, to run once every task has\n"
      "# ended (it is `bash {script_raw} collect` by hand). A finished point is not run\n"
      "# again: resubmitting the script reruns only the points that failed.\n"
      "#SBATCH --job-name=diefill-sweep-{name}\n"
      "#SBATCH --array=0-{last}\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task={cpus}\n"
      "#SBATCH --output={out_raw}/slurm-%A_%a.log\n"
      "set -euo pipefail\n"
      "diefill={exe}\n"
      "cd {cwd}\n"
      "if [ \"${{1:-}}\" = collect ]; then\n"
      "  exec \"$diefill\" sweep {collect_args} --collect-only\n"
      "fi\n"
      "task=${{SLURM_ARRAY_TASK_ID:?run this script with sbatch, or as: bash {script} collect}}\n"
      "if [ \"$task\" = 0 ]; then\n"
      "  sbatch --dependency=afterany:\"$SLURM_ARRAY_JOB_ID\" --job-name=diefill-sweep-{name}-collect \\\n"
      "    --output={out}/slurm-collect-%j.log --wrap \"bash {script} collect\" ||\n"
      "    echo \"could not submit the collect step; when every task has ended, run: bash {script_raw} collect\" >&2\n"
      "fi\n"
      "echo \"point $task: $(sed -n \"$((task + 2))p\" {out}/points.csv) (columns: $(head -n 1 {out}/points.csv))\"\n"
      "exec \"$diefill\" sweep {args} --point \"$task\"\n",
      fmt::arg("name", s.name), fmt::arg("n", s.points.size()), fmt::arg("script", shell_quote(script.string())),
      fmt::arg("out_raw", s.dir.string()), fmt::arg("script_raw", script.string()), fmt::arg("mode", s.mode),
      fmt::arg("out", shell_quote(s.dir.string())), fmt::arg("last", s.points.size() - 1),
      fmt::arg("cpus", o.dem_only ? o.threads : 1), fmt::arg("exe", shell_quote(self_executable().string())),
      fmt::arg("cwd", shell_quote(cwd)), fmt::arg("collect_args", collect_args), fmt::arg("args", args));
  io::write_file_atomically(script, text);
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  fmt::print("Wrote the Slurm job array {} ({} tasks, points in {}). Submit it with: sbatch {}\n", script.string(),
             s.points.size(), (s.dir / "points.csv").string(), script.string());
}

const Point& find_point(const Sweep& s, const std::string& which) {
  for (const Point& p : s.points) {
    if (p.id == which) return p;
  }
  size_t index = 0;
  try {
    size_t used = 0;
    index = std::stoul(which, &used);
    if (used != which.size()) throw std::invalid_argument(which);
  } catch (const std::exception&) {
    index = s.points.size();
  }
  if (index >= s.points.size()) {
    throw std::runtime_error(fmt::format("--point {}: the sweep has points {} to {} (0 to {}).", which,
                                         s.points.front().id, s.points.back().id, s.points.size() - 1));
  }
  return s.points[index];
}

}  // namespace

Command add_sweep_command(CLI::App& app) {
  auto options = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand(
      "sweep",
      "Run a study for every combination of values (--set KEY=V1,V2,...), N at a time, resumable; collect the metrics");
  sub->add_option("study", options->file, "Study file (TOML), e.g. studies/ci-small.toml")->required();
  sub->add_option(
      "--set", options->assignments,
      "A key and its values, as section.key=V1,V2,... (repeatable; one value: a fixed override). Values are "
      "split on commas outside brackets, braces and quotes: --set 'die.open_edges=[9],[9, 10]' is two values");
  sub->add_option("--out", options->out, "Sweep folder (default: out/sweeps/STUDY)");
  sub->add_option("--jobs", options->jobs, "Points run at a time")->capture_default_str();
  sub->add_flag("--dem-only", options->dem_only,
                "Run only the DEM (`diefill dem`) for each point, not the whole study");
  sub->add_option("--threads", options->threads, "DEM solver threads of each point (with --dem-only)")
      ->capture_default_str();
  sub->add_flag("--force", options->force, "Run every point again, even those finished earlier");
  sub->add_flag("--collect-only", options->collect_only,
                "Run nothing: collect the finished points into sweep.csv and the plot");
  sub->add_option("--point", options->point,
                  "Run this one point only (its id, p003, or index, 3), without collecting: a Slurm array task");
  sub->add_option("--emit-slurm", options->emit_slurm,
                  "Run nothing: write the sweep as a Slurm job array script to this file");
  sub->add_option(
      "--metric", options->metric,
      "Column of sweep.csv to plot against the first swept key (default: fill_ratio, else dem.solid_fraction_mean)");
  sub->add_flag("--no-plot", options->no_plot, "Write sweep.csv and sweep.json but no plot");
  return {
      sub, [options] {
        const SweepOptions& o = *options;
        if (o.jobs < 1)
          throw std::runtime_error(
              fmt::format("--jobs {}: give the number of points to run at a time, 1 or more.", o.jobs));
        if (o.threads < 1) throw std::runtime_error(fmt::format("--threads {}: give 1 or more.", o.threads));
        const auto start = Clock::now();
        const Sweep s = make_sweep(o);
        const Point* only = o.point.empty() ? nullptr : &find_point(s, o.point);
        prepare_folder(s.dir);
        write_points_csv(s);
        if (!o.emit_slurm.empty()) {
          emit_slurm(s, o);
          return 0;
        }
        if (only) {
          const RunCounts c = run_points(s, o, {only});
          return c.failed.empty() ? 0 : stop_signal ? 130 : 1;
        }
        RunCounts counts;
        if (!o.collect_only) {
          std::vector<std::string> shape;
          for (const Axis& a : s.axes) {
            if (a.values.size() > 1) shape.push_back(fmt::format("{} x {}", a.key, a.values.size()));
          }
          fmt::print("Sweep {}: {} points ({}), {}, {} at a time, in {}\n", s.name, s.points.size(),
                     fmt::join(shape, ", "), o.dem_only ? "DEM only" : "whole studies", o.jobs, s.dir.string());
          std::vector<const Point*> all;
          for (const Point& p : s.points) all.push_back(&p);
          counts = run_points(s, o, all);
        }
        const bool interrupted = stop_signal != 0;
        const bool plotted = collect(s, o);
        if (interrupted) {
          fmt::print("Sweep {} interrupted; run the same command again to go on (finished points are kept).\n", s.name);
          return 130;
        }
        int done = 0;
        for (const Point& p : s.points) done += status_of(s, p) == Status::done;
        if (o.collect_only) {
          fmt::print("Sweep {}: {} of {} points done. Table: {}\n", s.name, done, s.points.size(),
                     (s.dir / "sweep.csv").string());
        } else {
          fmt::print("Sweep {}: {} points: {} ran, {} finished earlier (skipped), {} failed; {:.1f} s. Table: {}\n",
                     s.name, s.points.size(), counts.ran, counts.skipped, counts.failed.size(),
                     std::chrono::duration<double>(Clock::now() - start).count(), (s.dir / "sweep.csv").string());
        }
        if (!counts.failed.empty()) {
          fmt::print(stderr,
                     "diefill: error: {} of {} points failed ({}); each one's log.txt says why. Run the same command "
                     "again to retry them (finished points are kept).\n",
                     counts.failed.size(), s.points.size(), fmt::join(counts.failed, ", "));
          return 1;
        }
        if (!plotted) {
          fmt::print(stderr,
                     "diefill: error: the sweep's plot (scripts/plot_sweep.py) failed; see its message above. "
                     "sweep.csv is written.\n");
          return 1;
        }
        return 0;
      }};
}

}  // namespace diefill::cli
