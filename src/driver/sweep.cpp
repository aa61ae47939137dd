#include "src/driver/sweep.hpp"

#include "src/driver/estimate.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "src/deck/config.hpp"
#include "src/io/json.hpp"
#include "src/io/run_directory.hpp"
#include "src/io/summary.hpp"

namespace ignis {
namespace fs = std::filesystem;

SweepInterrupted::SweepInterrupted(int sig, std::vector<CaseResult> done)
    : std::runtime_error(fmt::format("sweep interrupted by signal {}", sig)),
      signal(sig),
      finished(std::move(done)) {}

namespace {

// SIGINT and SIGTERM only record themselves here; the sweep's loop acts on them.
volatile std::sig_atomic_t g_signal = 0;  // the last signal received
volatile std::sig_atomic_t g_signals = 0; // how many were received

extern "C" void on_sweep_signal(int sig) {
  g_signal = sig;
  g_signals = g_signals + 1;
}

// Installs the handlers for the sweep's lifetime and restores the previous ones after it.
class StopSignals {
 public:
  StopSignals() {
    g_signal = 0;
    g_signals = 0;
    struct sigaction sa {};
    sa.sa_handler = on_sweep_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: a sleep or wait returns early on the signal
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

void sleep_briefly() {
  const timespec ts{0, 20'000'000};  // 20 ms
  nanosleep(&ts, nullptr);
}

// One look at the children: reaps one that ended, or waits briefly; false when waitpid
// fails for another reason (no children left, errno says why).
template <class Reap>
bool poll_children(Reap&& reap) {
  int status = 0;
  const pid_t pid = waitpid(-1, &status, WNOHANG);
  if (pid > 0) {
    reap(pid, status);
    return true;
  }
  if (pid == 0 || errno == EINTR) {
    sleep_briefly();
    return true;
  }
  return false;
}

std::optional<std::string> read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string key_setting(const std::string& key, double value) {
  return fmt::format("{}={:.17g}", key, value);
}

// The deck echo a case's summary.json must hold to be that case's run.
std::string case_echo(const SweepOptions& opt, const std::string& key, double value) {
  auto sets = opt.sets;
  sets.push_back(key_setting(key, value));
  return io::deck_echo(deck::Deck::load(opt.deck, sets)).dump();
}

// The running binary itself: /proc/self/exe stays valid even when the file is rebuilt or
// removed during a long sweep, and every case then runs the same code as the sweep.
std::string self_executable() {
  if (!fs::exists("/proc/self/exe"))
    throw std::runtime_error("sweep: cannot find the ignis executable (/proc/self/exe)");
  return "/proc/self/exe";
}

// The running binary's path, for a launcher to start: a launcher execs it in another process
// (on a cluster, on another node), where /proc/self/exe would name that process's own
// program. Unlike /proc/self/exe it names a file, not this process's image: a rebuild during
// the sweep is what its later cases run. On a cluster the path must be on a file system the
// compute nodes share, as srun needs anyway.
std::string self_path() {
  static const std::string path = [] {
    char buf[PATH_MAX];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0)
      throw std::runtime_error(fmt::format("sweep: cannot read /proc/self/exe: {}", std::strerror(errno)));
    std::string p(buf, static_cast<std::size_t>(n));
    const std::string deleted = " (deleted)";
    if (p.size() > deleted.size() && p.compare(p.size() - deleted.size(), deleted.size(), deleted) == 0)
      p.resize(p.size() - deleted.size());
    return p;
  }();
  return path;
}

bool is_executable_file(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(path.c_str(), X_OK) == 0;
}

// fork + exec of one case, its stdout and stderr into `log`: `exe` (a path, not searched on
// PATH) with `args` as its argv. The child gets SIGTERM when the sweep dies
// (PR_SET_PDEATHSIG), so that killing the sweep, even with SIGKILL, ends its cases too (with
// a launcher, the launcher gets it and ends its ranks). Only async-signal-safe calls between
// fork and exec.
pid_t spawn_case(const std::string& exe, std::vector<std::string> args, const std::string& log) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(fmt::format("sweep: cannot fork: {}", std::strerror(errno)));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the sweep died before prctl
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) _exit(127);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    if (fd > STDERR_FILENO) close(fd);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

// A case's summary.json, if it is a finished run of this case's deck: the same deck echo,
// and an exit other than "interrupted". Anything else (absent, unreadable, another deck, an
// interrupted run) is not this case's result.
std::optional<io::Json> finished_summary(const std::string& dir, const std::string& echo,
                                         std::string* why = nullptr) {
  auto say = [&](std::string w) {
    if (why) *why = std::move(w);
    return std::nullopt;
  };
  const auto text = read_text(dir + "/summary.json");
  if (!text) return say("no summary.json");
  try {
    io::Json s = io::Json::parse(*text, dir + "/summary.json");
    if (s.at("deck").dump() != echo) return say("summary.json is another deck's run");
    if (s.at("exit").is_null()) return say("summary.json has no exit");
    if (s.at("exit").string() == "interrupted") return say("interrupted");
    return s;
  } catch (const std::exception& e) {
    return say(fmt::format("unreadable summary.json: {}", e.what()));
  }
}

void fill_figures(CaseResult& r, const io::Json& s) {
  r.exit = s.at("exit").string();
  r.wall_s = s.at("wall_s").is_null() ? 0.0 : s.at("wall_s").number();
  r.has_reaction = !s.at("f_d").is_null();
  if (r.has_reaction) {
    r.f_d = s.at("f_d").number();
    r.max_F = s.at("max_F").number();
    r.detonated = s.at("detonated").boolean();
    r.L_run_mm = s.at("L_run_mm").is_null() ? -1.0 : s.at("L_run_mm").number();
  }
}

// The result of a case whose child ended with `status`.
CaseResult read_result(double value, const std::string& dir, int status, const std::string& echo) {
  CaseResult r;
  r.value = value;
  r.dir = dir;
  const bool signalled = WIFSIGNALED(status);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  const std::string how = signalled ? fmt::format("killed by signal {}", WTERMSIG(status))
                                    : fmt::format("exit code {}", r.exit_code);
  std::string why;
  const auto s = finished_summary(dir, echo, &why);
  if (!s) {
    r.exit = fmt::format("{} ({}; see the case's log)", why, how);
    if (r.exit_code == 0) r.exit_code = 1;
    return r;
  }
  try {
    fill_figures(r, *s);
  } catch (const std::exception& e) {
    r.exit = fmt::format("unreadable summary.json: {} ({})", e.what(), how);
    if (r.exit_code == 0) r.exit_code = 1;
    return r;
  }
  r.finished = !signalled;
  return r;
}

// A case an earlier sweep into this directory finished, read from its summary.json.
std::optional<CaseResult> resumed_result(double value, const std::string& dir,
                                         const std::string& echo) {
  const auto s = finished_summary(dir, echo);
  if (!s) return std::nullopt;
  CaseResult r;
  r.value = value;
  r.dir = dir;
  try {
    fill_figures(r, *s);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  r.exit_code = r.exit == "ok" ? 0 : 2;
  r.finished = r.resumed = true;
  return r;
}

std::string describe(const CaseResult& r) {
  if (r.exit_code != 0) return "FAILED: " + r.exit;
  if (!r.has_reaction) return "ok (no reaction)";
  return r.detonated ? fmt::format("f_d = {:.3f}, detonated, L_run = {:.3f} mm", r.f_d, r.L_run_mm)
                     : fmt::format("f_d = {:.3f}, no detonation", r.f_d);
}

void write_csv(const std::string& path, const std::string& key, std::vector<CaseResult> rows) {
  std::sort(rows.begin(), rows.end(),
            [](const CaseResult& a, const CaseResult& b) { return a.value < b.value; });
  std::string out = key + ",f_d,max_F,detonated,L_run_mm,wall_s,exit\n";
  for (const auto& r : rows) {
    auto num = [&](double v) { return r.has_reaction ? fmt::format("{:.6g}", v) : std::string(); };
    // The value in its shortest exact form, so that close values stay apart.
    out += fmt::format("{},{},{},{},{},{:.3f},\"{}\"\n", r.value, num(r.f_d), num(r.max_F),
                       r.has_reaction ? (r.detonated ? "true" : "false") : "",
                       r.has_reaction && r.L_run_mm >= 0 ? fmt::format("{:.6g}", r.L_run_mm) : "",
                       r.wall_s, r.exit_code == 0 ? "ok" : "failed");
  }
  io::write_file_atomically(path, out);
}

// Fails before any case starts if the deck, the overrides or the key are wrong, or if
// `jobs` cases at once (each as large as the larger end of the range) need more memory than
// the machine has, or all `cases` more disk than there is (ResourceRefusal, exit 3).
void validate_deck(const SweepOptions& opt, const std::string& key, double first, double last,
                   std::size_t cases) {
  RunEstimate largest;
  for (double value : {first, last}) {
    auto sets = opt.sets;
    sets.push_back(key_setting(key, value));
    const RunEstimate e = estimate_run(make_config(deck::Deck::load(opt.deck, sets)));
    if (e.memory_bytes > largest.memory_bytes) largest.memory_bytes = e.memory_bytes;
    if (e.output_bytes > largest.output_bytes) largest.output_bytes = e.output_bytes;
  }
  const double at_once = static_cast<double>(std::min<std::size_t>(cases, static_cast<std::size_t>(opt.jobs)));
  const double memory = available_memory_bytes();
  // With a launcher the cases run where it places them (other nodes, for srun), so this
  // machine's memory says nothing about theirs; each case's `ignis run` still refuses, exit 3,
  // what its own machine cannot hold.
  if (opt.launcher.empty() && memory > 0 && at_once * largest.memory_bytes > memory)
    throw ResourceRefusal(fmt::format(
        "sweep: {:.0f} cases at once need about {} of memory ({} each) and the machine has {} "
        "available: lower --jobs, or the cases' resolution",
        at_once, bytes_text(at_once * largest.memory_bytes), bytes_text(largest.memory_bytes),
        bytes_text(memory)));
  const double disk = static_cast<double>(io::free_space(opt.out));
  const double output = static_cast<double>(cases) * largest.output_bytes;
  if (output > disk)
    throw ResourceRefusal(fmt::format(
        "sweep: {} cases write about {} and {} has {} free: set output.snapshots=false or raise "
        "output.snapshot_interval_us with --set, or sweep fewer values",
        cases, bytes_text(output), opt.out, bytes_text(disk)));
}

// What identifies a sweep in its directory's sweep.json (claim_directory adds the launcher,
// which is recorded there but is not part of the identity).
io::Json sweep_identity(const SweepOptions& opt, const std::string& mode, const std::string& key,
                        const std::vector<double>& range) {
  io::Json j(io::Json::Object{});
  j.set("mode", mode);
  std::error_code ec;
  const fs::path deck = fs::weakly_canonical(opt.deck, ec);
  j.set("deck", ec ? opt.deck : deck.string());
  io::Json::Array sets;
  for (const auto& s : opt.sets) sets.emplace_back(s);
  j.set("sets", io::Json(std::move(sets)));
  j.set("key", key);
  j.set("range", io::Json(range));
  return j;
}

bool is_sweep_entry(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.rfind("case-", 0) == 0 || name == "logs" || name == "sweep.csv" ||
         name == "critical.json" || name == "sweep.json" ||
         (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0);
}

// A sweep's directory stays locked (flock of sweep.lock) while the sweep runs, so that two
// sweeps cannot run into one directory at once.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir) {
    const std::string path = dir + "/sweep.lock";
    fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw std::runtime_error(fmt::format("sweep: cannot create {}: {}", path, std::strerror(errno)));
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      close(fd_);
      throw std::runtime_error(
          fmt::format("sweep: another sweep is running in {} (it holds {})", dir, path));
    }
  }
  ~DirectoryLock() { close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

bool holds_files(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != "sweep.lock") return true;
  return false;
}

// A sweep.json's text as compared with another's: with its launcher blanked (a copy, at the
// position of the key or appended, as in a sweep.json from before the launcher was recorded).
// The launcher is not part of a sweep's identity: it decides where and on how many ranks the
// cases run, not their physics (a case's deck, and so its result, is the same), so a sweep
// resumed with another launcher, or none, is the same sweep and keeps its finished cases.
std::string without_launcher(const io::Json& sweep_json) {
  io::Json copy = io::Json::parse(sweep_json.dump(), "sweep.json");  // Json copies share state
  copy.set("launcher", nullptr);
  return copy.dump();
}

// Whether the existing directory opt.out must be cleared for this sweep; throws UsageError
// when it holds another sweep or other files and --overwrite was not given.
bool must_clear(const SweepOptions& opt, const io::Json& identity) {
  const std::string path = opt.out + "/sweep.json";
  const auto old = read_text(path);
  if (!old) {
    if (!holds_files(opt.out)) return false;
    if (!opt.overwrite)
      throw UsageError(fmt::format(
          "sweep: {} is not empty and holds no sweep.json (not a sweep's directory, or a "
          "sweep from before sweep.json); give --overwrite to remove its case-* directories, "
          "logs and tables and run this sweep there, or choose another --out",
          opt.out));
    return true;
  }
  std::string old_dump = "(unreadable)", old_line = "unreadable";
  try {
    const io::Json j = io::Json::parse(*old, path);
    old_line = j.dump(0);
    std::replace(old_line.begin(), old_line.end(), '\n', ' ');
    old_dump = without_launcher(j);
  } catch (const std::exception&) {
  }
  if (old_dump != without_launcher(identity) && !opt.overwrite)
    throw UsageError(fmt::format(
        "sweep: {} holds a different sweep (its sweep.json: {}); give --overwrite to remove "
        "its cases and run this one there, or choose another --out",
        opt.out, old_line));
  return opt.overwrite;  // another sweep replaced, or the same one run afresh
}

// Makes opt.out this sweep's directory, locked: a new or empty one, or one holding this same
// sweep (resumed: its finished cases are kept). A directory holding another sweep, or files
// that are no sweep's, is refused unless --overwrite, which removes the old sweep's cases,
// logs and tables first (and nothing else).
std::unique_ptr<DirectoryLock> claim_directory(const SweepOptions& opt, const io::Json& identity) {
  if (fs::exists(opt.out) && !fs::is_directory(opt.out))
    throw UsageError(fmt::format("sweep: --out {} exists and is not a directory", opt.out));
  const bool existed = fs::exists(opt.out);
  fs::create_directories(opt.out);
  const std::string lock_path = opt.out + "/sweep.lock";
  const bool had_lock = fs::exists(lock_path);
  auto lock = std::make_unique<DirectoryLock>(opt.out);
  bool clear = false;
  try {
    clear = existed && must_clear(opt, identity);
  } catch (const UsageError&) {  // refused: leave the directory as it was
    lock.reset();
    std::error_code ec;
    if (!had_lock) fs::remove(lock_path, ec);
    throw;
  }
  if (clear)
    for (const auto& e : fs::directory_iterator(opt.out))
      if (is_sweep_entry(e.path())) fs::remove_all(e.path());
  // The launcher this run of the sweep uses, recorded (a record, not the identity: see
  // without_launcher); [] without one.
  io::Json written = io::Json::parse(identity.dump(), "sweep.json");
  io::Json::Array launcher;
  for (const auto& w : opt.launcher) launcher.emplace_back(w);
  written.set("launcher", io::Json(std::move(launcher)));
  io::write_file_atomically(opt.out + "/sweep.json", written.dump());
  return lock;
}

}  // namespace

Criterion parse_criterion(const std::string& name) {
  if (name == "detonates") return Criterion::detonates;
  if (name == "within_L0") return Criterion::within_L0;
  throw UsageError("--criterion: expected one of detonates, within_L0, got '" + name + "'");
}

std::string criterion_name(Criterion c) {
  return c == Criterion::detonates ? "detonates (f_d > 0)" : "within_L0 (f_d >= 1)";
}

std::vector<double> vary_values(const std::string& key, double a, double b, double step) {
  const std::string what = fmt::format("--vary {}={}:{}:{}", key, a, b, step);
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(step))
    throw UsageError(fmt::format("{}: expected finite numbers a:b:step", what));
  if (step == 0) throw UsageError(fmt::format("{}: expected a non-zero step", what));
  if ((b - a) * step < 0)
    throw UsageError(fmt::format("{}: a step of {} never reaches b = {} from a = {}: expected a "
                                 "step of the sign of b - a, {}",
                                 what, step, b, a, b > a ? "positive" : "negative"));
  const double span = (b - a) / step;  // >= 0; infinite if b - a overflows
  if (!(span + 1 <= static_cast<double>(kMaxCases)))
    throw UsageError(fmt::format("{}: {:.4g} cases; expected at most {} (a larger step or a "
                                 "narrower range)",
                                 what, std::floor(span) + 1, kMaxCases));
  // b itself is a case when it lies a whole number of steps from a up to rounding: (b - a)
  // / step loses the digits that a and b share.
  long n = static_cast<long>(std::floor(span));
  const double slack = 1e-9 * std::abs(step) + 8 * DBL_EPSILON * std::max(std::abs(a), std::abs(b));
  if (n + 1 < kMaxCases && std::abs(a + static_cast<double>(n + 1) * step - b) <= slack) ++n;
  std::vector<double> values;
  for (long k = 0; k <= n; ++k) values.push_back(a + static_cast<double>(k) * step);
  if (values.empty()) throw UsageError(fmt::format("{}: no cases to run", what));
  for (std::size_t k = 1; k < values.size(); ++k)
    if (values[k] == values[k - 1])
      throw UsageError(fmt::format("{}: the step {} is below the spacing of doubles near {}: "
                                   "expected a step of at least {:.3g}",
                                   what, step, values[k],
                                   64 * DBL_EPSILON * std::max(std::abs(a), std::abs(b))));
  return values;
}

void check_critical_range(const std::string& key, double lo, double hi, double tol) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
    throw UsageError(fmt::format("--critical {}={}:{}: expected finite lo:hi with lo < hi", key,
                                 lo, hi));
  if (!std::isfinite(tol) || !(tol > 0))
    throw UsageError(fmt::format("--tol {}: expected a finite tolerance > 0", tol));
  const double min_tol = 64 * DBL_EPSILON * std::max(std::abs(lo), std::abs(hi));
  if (tol < min_tol)
    throw UsageError(fmt::format("--tol {}: below the spacing of doubles at --critical {}={}:{}; "
                                 "expected a tolerance of at least {:.3g} (64 DBL_EPSILON "
                                 "max(|lo|, |hi|))",
                                 tol, key, lo, hi, min_tol));
}

std::string case_dir_name(std::size_t index, const std::string& key, double value) {
  // The value's shortest exact form (fmt's "{}"): it reads back as the same double, so two
  // distinct values never share a name; its characters (digits, '.', '-', '+', 'e') and a
  // deck key's are safe in a file name.
  return fmt::format("case-{:04d}_{}={}", index, key, value);
}

namespace {
const char* const kLauncherExample = "e.g. --launcher \"srun -n 64 --exclusive\"";
}

std::vector<std::string> parse_launcher(const std::string& text) {
  std::vector<std::string> words;
  std::istringstream in(text);  // >> splits on any whitespace
  for (std::string w; in >> w;) words.push_back(w);
  if (words.empty())
    throw UsageError(fmt::format("--launcher '{}': expected a program and its arguments, {}",
                                 text, kLauncherExample));
  return words;
}

std::string resolve_launcher(const std::vector<std::string>& launcher) {
  if (launcher.empty()) return "";
  std::string line;
  for (const auto& w : launcher) line += (line.empty() ? "" : " ") + w;
  const std::string& program = launcher.front();
  if (program.empty() || program.find_first_not_of(" \t\n\v\f\r") == std::string::npos)
    throw UsageError(fmt::format("--launcher '{}': expected a program and its arguments, {}", line,
                                 kLauncherExample));
  if (program.find('/') != std::string::npos) {
    if (!is_executable_file(program))
      throw UsageError(fmt::format("--launcher '{}': {} is not an executable file (expected the "
                                   "path of an executable program, or a program on PATH)",
                                   line, program));
    return program;
  }
  const char* env = std::getenv("PATH");
  const std::string path = env ? env : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (true) {
    const std::size_t colon = path.find(':', start);
    const std::string dir = path.substr(start, colon == std::string::npos ? colon : colon - start);
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;  // "": the cwd
    if (is_executable_file(candidate)) return candidate;
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  throw UsageError(fmt::format("--launcher '{}': {} is not found on PATH (expected an executable "
                               "program such as srun or mpirun, or its path)",
                               line, program));
}

std::vector<std::string> case_argv(const SweepOptions& opt, const std::string& key, double value,
                                   const std::string& dir, bool dir_exists,
                                   const std::string& ignis_exe) {
  std::vector<std::string> args = opt.launcher;
  args.insert(args.end(), {ignis_exe, "run", opt.deck, "--out", dir});
  for (const auto& s : opt.sets) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), {"--set", key_setting(key, value)});
  if (dir_exists) args.push_back("--overwrite");
  return args;
}

std::vector<CaseResult> run_cases(const SweepOptions& opt, const std::string& key,
                                  const std::vector<double>& values, std::size_t first_index) {
  // Without a launcher the case is this binary itself (argv[0] "ignis"); with one, the
  // launcher's program (resolved as checked before the sweep began) starts this binary by path.
  const std::string exe = opt.launcher.empty() ? self_executable() : resolve_launcher(opt.launcher);
  const std::string ignis_exe = opt.launcher.empty() ? std::string("ignis") : self_path();
  fs::create_directories(opt.out + "/logs");
  std::vector<CaseResult> results(values.size());
  std::vector<std::string> echoes(values.size()), dirs(values.size());
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0;
  auto report = [&](std::size_t k) {
    ++done;
    const CaseResult& r = results[k];
    fmt::print("[{}/{}] {} = {}: {} ({})\n", done, values.size(), key, values[k],
               g_signal && !r.finished ? "not finished: " + r.exit : describe(r),
               r.resumed ? "resumed" : fmt::format("{:.1f} s", r.wall_s));
    std::fflush(stdout);
  };
  auto reap = [&](pid_t pid, int status) {
    const auto it = running.find(pid);
    if (it == running.end()) return;
    const std::size_t k = it->second;
    running.erase(it);
    results[k] = read_result(values[k], dirs[k], status, echoes[k]);
    report(k);
  };
  while (done < values.size() && !g_signal) {
    while (next < values.size() && static_cast<int>(running.size()) < opt.jobs && !g_signal) {
      const std::size_t k = next++;
      dirs[k] = opt.out + "/" + case_dir_name(first_index + k, key, values[k]);
      try {
        echoes[k] = case_echo(opt, key, values[k]);
      } catch (const std::exception& e) {  // this value makes no valid deck: the case fails
        results[k].value = values[k];
        results[k].dir = dirs[k];
        results[k].exit_code = 64;
        results[k].exit = e.what();
        results[k].finished = true;
        report(k);
        continue;
      }
      if (auto r = resumed_result(values[k], dirs[k], echoes[k])) {
        results[k] = *r;
        report(k);
        continue;
      }
      const bool exists = fs::exists(dirs[k]);
      // A summary left by an earlier run is never read as this one's.
      std::error_code ec;
      fs::remove(dirs[k] + "/summary.json", ec);
      const std::string log =
          opt.out + "/logs/" + case_dir_name(first_index + k, key, values[k]) + ".txt";
      running[spawn_case(exe, case_argv(opt, key, values[k], dirs[k], exists, ignis_exe), log)] = k;
    }
    if (running.empty()) continue;
    if (!poll_children(reap)) throw std::runtime_error(fmt::format("sweep: waitpid: {}", std::strerror(errno)));
  }
  if (!g_signal) return results;

  // Interrupted: end the running cases and wait for them (a second signal kills them).
  const int sig = g_signal, signals = g_signals;
  fmt::print(stderr, "sweep: signal {}: ending {} running case(s)\n", sig, running.size());
  for (const auto& [pid, k] : running) kill(pid, SIGTERM);
  bool killed = false;
  while (!running.empty()) {
    if (!killed && g_signals > signals) {
      fmt::print(stderr, "sweep: second signal: killing the running case(s)\n");
      for (const auto& [pid, k] : running) kill(pid, SIGKILL);
      killed = true;
    }
    if (!poll_children(reap)) break;  // no children left to wait for
  }
  std::vector<CaseResult> finished;
  for (std::size_t k = 0; k < next; ++k)
    if (results[k].finished) finished.push_back(results[k]);
  throw SweepInterrupted(sig, std::move(finished));
}

int sweep_vary(const SweepOptions& opt, const std::string& key, double a, double b, double step) {
  const auto values = vary_values(key, a, b, step);
  resolve_launcher(opt.launcher);
  validate_deck(opt, key, values.front(), values.back(), values.size());
  const auto lock = claim_directory(opt, sweep_identity(opt, "vary", key, {a, b, step}));
  StopSignals signals;
  std::vector<CaseResult> results;
  try {
    results = run_cases(opt, key, values);
  } catch (const SweepInterrupted& e) {
    write_csv(opt.out + "/sweep.csv", key, e.finished);
    fmt::print("{}/sweep.csv: interrupted (signal {}): {} of {} cases finished\n", opt.out,
               e.signal, e.finished.size(), values.size());
    return 2;
  }
  write_csv(opt.out + "/sweep.csv", key, results);
  const auto resumed = std::count_if(results.begin(), results.end(),
                                     [](const CaseResult& r) { return r.resumed; });
  fmt::print("{}/sweep.csv: {} cases, {} run, {} resumed\n", opt.out, results.size(),
             results.size() - static_cast<std::size_t>(resumed), resumed);
  const bool all_ok = std::all_of(results.begin(), results.end(),
                                  [](const CaseResult& r) { return r.exit_code == 0; });
  return all_ok ? 0 : 2;
}

int sweep_critical(const SweepOptions& opt, const std::string& key, double lo, double hi,
                   double tol, Criterion criterion) {
  check_critical_range(key, lo, hi, tol);
  resolve_launcher(opt.launcher);
  // Bisection rounds of `jobs` points until the bracket is below tol, and the two ends and
  // the check runs.
  const double bisections = std::ceil(std::log((hi - lo) / tol) / std::log(opt.jobs + 1.0));
  validate_deck(opt, key, lo, hi,
                static_cast<std::size_t>(2 + std::max(0.0, bisections) * opt.jobs + opt.check_points));
  io::Json identity = sweep_identity(opt, "critical", key, {lo, hi});
  identity.set("tol", tol);
  identity.set("criterion", criterion_name(criterion));
  const auto lock = claim_directory(opt, identity);
  StopSignals signals;
  auto passes = [criterion](const CaseResult& r) {
    if (r.exit_code != 0) throw std::runtime_error("sweep: a case failed: " + r.exit + " (" + r.dir + ")");
    if (!r.has_reaction)
      throw std::runtime_error("sweep --critical needs a reactive deck (reaction.enabled = true)");
    return criterion == Criterion::detonates ? r.f_d > 0 : r.f_d >= 1;
  };
  auto bracket_json = [&](long runs) {
    io::Json j(io::Json::Object{});
    j.set("key", key);
    j.set("lo", lo);
    j.set("hi", hi);
    j.set("critical", 0.5 * (lo + hi));
    j.set("criterion", criterion_name(criterion));
    j.set("tol", tol);
    j.set("runs", runs);
    return j;
  };
  std::vector<CaseResult> all;
  bool bracketed = false;
  int rounds = 0;
  std::vector<double> checks;
  try {
    all = run_cases(opt, key, {lo, hi});
    if (passes(all[0]) || !passes(all[1]))
      throw std::runtime_error(fmt::format(
          "sweep --critical: {} = {:g} must fail and {:g} must pass the criterion {}; got {} and {}",
          key, lo, hi, criterion_name(criterion), describe(all[0]), describe(all[1])));
    bracketed = true;
    bool monotonic = true;
    while (hi - lo > tol) {
      // With tol >= 64 ulp the bracket is below tol within ~50 rounds; the bound is a guard.
      if (++rounds > kMaxRounds)
        throw std::runtime_error(fmt::format("sweep --critical: no bracket narrower than {} after "
                                             "{} rounds ({} .. {})",
                                             tol, kMaxRounds, lo, hi));
      if (g_signal) throw SweepInterrupted(g_signal, {});
      // jobs interior points per round shrink the bracket by jobs + 1.
      const int k = std::max(1, opt.jobs);
      std::vector<double> points;
      for (int j = 1; j <= k; ++j) {
        const double p = lo + (hi - lo) * j / (k + 1);
        if (p > lo && p < hi && (points.empty() || p > points.back())) points.push_back(p);
      }
      if (points.empty())
        throw std::runtime_error(fmt::format("sweep --critical: no double between {} and {}", lo, hi));
      const auto round = run_cases(opt, key, points, all.size());
      all.insert(all.end(), round.begin(), round.end());
      double new_lo = lo, new_hi = hi;
      bool found = false;
      for (std::size_t j = 0; j < round.size(); ++j) {
        if (passes(round[j])) {
          new_hi = round[j].value;
          found = true;
          break;
        }
        new_lo = round[j].value;
      }
      for (std::size_t j = 0; j < round.size(); ++j)
        if (round[j].value > new_hi && !passes(round[j])) monotonic = false;
      if (!found) new_lo = round.back().value;
      lo = new_lo;
      hi = new_hi;
    }
    for (int k = 1; k <= (opt.check_points + 1) / 2; ++k) checks.push_back(hi + 2.0 * k * tol);
    for (int k = 1; k <= opt.check_points / 2; ++k) checks.push_back(lo - 2.0 * k * tol);
    std::vector<std::string> offenders;
    if (!checks.empty()) {
      if (g_signal) throw SweepInterrupted(g_signal, {});
      const auto round = run_cases(opt, key, checks, all.size());
      all.insert(all.end(), round.begin(), round.end());
      for (const auto& r : round)
        if (passes(r) != (r.value > hi))
          offenders.push_back(fmt::format("{:g} {}", r.value, passes(r) ? "passes" : "fails"));
    }
    for (const auto& r : all)
      if (r.value > hi && !passes(r)) offenders.push_back(fmt::format("{:g} fails", r.value));
    std::sort(offenders.begin(), offenders.end());
    offenders.erase(std::unique(offenders.begin(), offenders.end()), offenders.end());
    monotonic = monotonic && offenders.empty();
    write_csv(opt.out + "/sweep.csv", key, all);
    io::Json j = bracket_json(static_cast<long>(all.size()));
    j.set("monotonic", monotonic);
    io::Json::Array off;
    for (const auto& o : offenders) off.emplace_back(o);
    j.set("not_monotonic_at", io::Json(std::move(off)));
    j.set("check_points", static_cast<long>(checks.size()));
    j.set("interrupted", false);
    io::write_file_atomically(opt.out + "/critical.json", j.dump());
    fmt::print("critical {} = {:.4f} (bracket {:.4f} .. {:.4f}, {} runs, criterion {}){}\n", key,
               0.5 * (lo + hi), lo, hi, all.size(), criterion_name(criterion),
               monotonic ? fmt::format(", monotonic over {} checks beside the bracket", checks.size())
                         : " -- outcome NOT monotonic in the key: see critical.json and sweep.csv");
    return 0;
  } catch (const SweepInterrupted& e) {
    // The cases of the rounds that ended, and those of the round cut short that finished;
    // the bracket is the one those ended rounds reached.
    all.insert(all.end(), e.finished.begin(), e.finished.end());
    write_csv(opt.out + "/sweep.csv", key, all);
    if (bracketed) {
      io::Json j = bracket_json(static_cast<long>(all.size()));
      j.set("monotonic", nullptr);
      j.set("interrupted", true);
      io::write_file_atomically(opt.out + "/critical.json", j.dump());
    }
    fmt::print("{}: interrupted (signal {}) after {} runs; {}\n", opt.out, e.signal, all.size(),
               bracketed ? fmt::format("bracket {} .. {} in critical.json", lo, hi)
                         : std::string("no bracket yet"));
    return 2;
  }
}

}  // namespace ignis
