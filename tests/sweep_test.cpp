// `ignis sweep`: case names that cannot collide, ranges and tolerances refused before any
// case runs, resuming into the sweep's own directory, another sweep's directory refused,
// SIGTERM / SIGKILL of the sweep ending its cases, and --launcher (a script standing in for
// srun starts every case; bad launchers refused). The sweeps run the ignis binary on
// tiny decks (a fraction of a second each).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "src/driver/sweep.hpp"
#include "src/io/json.hpp"
#include "tests/test_support.hpp"

using namespace ignis;
namespace fs = std::filesystem;

namespace {

const std::string kDeck = std::string(IGNIS_SOURCE_DIR) + "/examples/1d/flyer_inert.toml";
// A few milliseconds a case.
const std::vector<std::string> kTiny = {"--set", "resolution.d_over_dx=5", "--set",
                                        "time.end_us=0.02", "--set", "output.snapshots=false"};

std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Starts the ignis binary with `args`, its stdout and stderr into `log`.
pid_t start_ignis(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> all = {IGNIS_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::ofstream(log, std::ios::trunc).close();  // no earlier run's lines are read as this one's
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) _exit(126);
    dup2(fd, 1);
    dup2(fd, 2);
    execv(IGNIS_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

// Waits for `pid` up to `seconds`; its wait status, or -1 (killed) on the timeout.
int wait_for(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

struct Ran {
  int code;  // the exit code; -1 if it did not exit normally in time
  std::string output;
};

Ran run_ignis(const std::vector<std::string>& args, const std::string& log) {
  const int status = wait_for(start_ignis(args, log), 60);
  return {status >= 0 && WIFEXITED(status) ? WEXITSTATUS(status) : -1, test::read_file(log)};
}

std::vector<std::string> case_dirs(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("case-", 0) == 0) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

std::size_t data_rows(const std::string& csv_path) {
  const std::string csv = test::read_file(csv_path);
  return static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) - 1;
}

// The live processes whose command line mentions `text` (zombies have none).
std::vector<pid_t> processes_mentioning(const std::string& text) {
  std::vector<pid_t> pids;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = test::read_file(e.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(text) != std::string::npos) pids.push_back(std::stoi(name));
  }
  return pids;
}

bool wait_until(double seconds, const std::function<bool()>& done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

template <class F>
std::string usage_error(F f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no UsageError)";
}

}  // namespace

TEST(Sweep, CaseNamesKeepCloseValuesApart) {
  const double v = 2.2;
  EXPECT_NE(case_dir_name(1, "flyer.velocity_km_s", v),
            case_dir_name(1, "flyer.velocity_km_s", v + 1e-9));
  // Even adjacent doubles, and the name holds the value exactly.
  const double next = std::nextafter(v, 3.0);
  EXPECT_NE(case_dir_name(1, "k", v), case_dir_name(1, "k", next));
  const std::string name = case_dir_name(3, "k", next);
  EXPECT_EQ(name.rfind("case-0003_k=", 0), 0u) << name;
  EXPECT_EQ(std::stod(name.substr(name.find('=') + 1)), next) << name;
  EXPECT_EQ(name.find_first_of("/ \\:*?\"<>|"), std::string::npos) << name;
}

TEST(Sweep, CloseValuesRunInTwoDirectories) {
  const std::string dir = test::fresh_dir("sweep_close");
  const auto r = run_ignis(cat({"sweep", kDeck, "--vary", "flyer.velocity_km_s=2.2:2.200000001:1e-9",
                                "--jobs", "2", "--out", dir},
                               kTiny),
                           dir + ".log");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto names = case_dirs(dir);
  ASSERT_EQ(names.size(), 2u) << r.output;
  for (const auto& n : names) EXPECT_TRUE(fs::exists(dir + "/" + n + "/summary.json")) << n;
  EXPECT_EQ(data_rows(dir + "/sweep.csv"), 2u);
}

TEST(Sweep, VaryRangesAreValidated) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(usage_error([&] { vary_values("k", 2, nan, 0.1); }).find("finite"), std::string::npos);
  EXPECT_NE(usage_error([&] { vary_values("k", 2, inf, 0.1); }).find("finite"), std::string::npos);
  EXPECT_NE(usage_error([&] { vary_values("k", -inf, 2, 0.1); }).find("finite"), std::string::npos);
  EXPECT_NE(usage_error([&] { vary_values("k", 1, 2, nan); }).find("finite"), std::string::npos);
  EXPECT_NE(usage_error([&] { vary_values("k", 1, 2, 0); }).find("non-zero"), std::string::npos);
  // A step that never reaches b: the sweep would be empty.
  EXPECT_NE(usage_error([&] { vary_values("k", 2, 1, 0.1); }).find("sign"), std::string::npos);
  EXPECT_NE(usage_error([&] { vary_values("k", 1, 2, -0.1); }).find("sign"), std::string::npos);
  // Too many cases, with the figure.
  const std::string many = usage_error([&] { vary_values("k", 0.1, 20, 1e-12); });
  EXPECT_NE(many.find("1.99e+13 cases"), std::string::npos) << many;
  EXPECT_NE(many.find("10000"), std::string::npos) << many;
  EXPECT_NE(usage_error([&] { vary_values("k", -1e308, 1e308, 1); }).find("at most"),
            std::string::npos);
  // A step below the doubles' spacing would give one value twice.
  EXPECT_NE(usage_error([&] { vary_values("k", 1, 1 + 4e-16, 1e-17); }).find("spacing"),
            std::string::npos);
  // Good ranges, b included despite rounding, either direction.
  EXPECT_EQ(vary_values("k", 2.2, 2.200000001, 1e-9).size(), 2u);
  EXPECT_EQ(vary_values("k", 1, 2, 0.1).size(), 11u);
  EXPECT_EQ(vary_values("k", 2, 1, -0.25).size(), 5u);
  EXPECT_EQ(vary_values("k", 3, 3, 1).size(), 1u);
  EXPECT_EQ(vary_values("k", 0, 9999, 1).size(), 10000u);
}

TEST(Sweep, CriticalToleranceAndBracketAreValidated) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string tiny = usage_error([] { check_critical_range("k", 1.5, 2.6, 1e-300); });
  EXPECT_NE(tiny.find("--tol 1e-300"), std::string::npos) << tiny;
  EXPECT_NE(tiny.find("at least 3.69e-14"), std::string::npos) << tiny;
  EXPECT_NE(usage_error([] { check_critical_range("k", 1.5, 2.6, 0); }).find("--tol"),
            std::string::npos);
  EXPECT_NE(usage_error([] { check_critical_range("k", 1.5, 2.6, -0.1); }).find("--tol"),
            std::string::npos);
  EXPECT_NE(usage_error([&] { check_critical_range("k", 1.5, 2.6, nan); }).find("--tol"),
            std::string::npos);
  EXPECT_NE(usage_error([] { check_critical_range("k", 2.6, 1.5, 0.01); }).find("lo < hi"),
            std::string::npos);
  EXPECT_NE(usage_error([] { check_critical_range("k", 2, 2, 0.01); }).find("lo < hi"),
            std::string::npos);
  EXPECT_NE(usage_error([&] { check_critical_range("k", nan, 2, 0.01); }).find("--critical"),
            std::string::npos);
  EXPECT_NO_THROW(check_critical_range("k", 1.5, 2.6, 1e-13));
}

TEST(Sweep, BadRangesExit64BeforeAnyCase) {
  const std::string dir = test::fresh_dir("sweep_usage");
  for (const std::string vary : {"flyer.velocity_km_s=2:nan:0.1", "flyer.velocity_km_s=2:inf:0.1",
                                 "flyer.velocity_km_s=2:1:0.1", "flyer.velocity_km_s=0.1:20:1e-12",
                                 "flyer.velocity_km_s=1:2"}) {
    const auto r = run_ignis({"sweep", kDeck, "--vary", vary, "--out", dir}, dir + ".log");
    EXPECT_EQ(r.code, 64) << vary << ": " << r.output;
    EXPECT_NE(r.output.find("--vary"), std::string::npos) << r.output;
  }
  const auto r = run_ignis({"sweep", kDeck, "--critical", "flyer.velocity_km_s=1.5:2.6", "--tol",
                        "1e-300", "--out", dir},
                       dir + ".log");
  EXPECT_EQ(r.code, 64) << r.output;
  EXPECT_NE(r.output.find("--tol"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Sweep, ChildGetsOverwriteOnlyForAnExistingDirectory) {
  SweepOptions opt;
  opt.deck = "d.toml";
  opt.sets = {"a=1"};
  const auto fresh = case_argv(opt, "k", 1.5, "out/case", false);
  EXPECT_EQ(std::count(fresh.begin(), fresh.end(), "--overwrite"), 0);
  EXPECT_EQ(fresh.back(), "k=1.5");
  const auto rerun = case_argv(opt, "k", 1.5, "out/case", true);
  EXPECT_EQ(std::count(rerun.begin(), rerun.end(), "--overwrite"), 1);
}

TEST(Sweep, ResumeSkipsFinishedCasesAndNeverReadsAStaleSummary) {
  const std::string dir = test::fresh_dir("sweep_resume");
  const auto args = cat(
      {"sweep", kDeck, "--vary", "flyer.velocity_km_s=2:2.5:0.5", "--jobs", "1", "--out", dir}, kTiny);
  const auto first = run_ignis(args, dir + ".log");
  ASSERT_EQ(first.code, 0) << first.output;
  const auto names = case_dirs(dir);
  ASSERT_EQ(names.size(), 2u);
  const std::string s0 = dir + "/" + names[0] + "/summary.json";
  const std::string s1 = dir + "/" + names[1] + "/summary.json";
  const auto t0 = fs::last_write_time(s0), t1 = fs::last_write_time(s1);

  const auto again = run_ignis(args, dir + ".log");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("2 cases, 0 run, 2 resumed"), std::string::npos) << again.output;
  EXPECT_EQ(fs::last_write_time(s0), t0);
  EXPECT_EQ(fs::last_write_time(s1), t1);
  EXPECT_EQ(data_rows(dir + "/sweep.csv"), 2u);

  // A summary of another deck in a case's directory: that case runs again, and the old
  // summary's figures (wall_s = 12345) are never reported as its.
  std::ofstream(s1) << R"({"deck": {"flyer": {"velocity_km_s": 9}}, "exit": "ok", "wall_s": 12345,)"
                       R"( "f_d": null})";
  const auto stale = run_ignis(args, dir + ".log");
  EXPECT_NE(stale.output.find("2 cases, 1 run, 1 resumed"), std::string::npos) << stale.output;
  EXPECT_EQ(stale.output.find("12345"), std::string::npos) << stale.output;
  EXPECT_EQ(test::read_file(dir + "/sweep.csv").find("12345"), std::string::npos);

  // Afresh (--overwrite clears the cases), then a run of the case's own deck that was
  // interrupted: it is not finished, so that case runs again and the other is resumed.
  const auto fresh = run_ignis(cat(args, {"--overwrite"}), dir + ".log");
  ASSERT_EQ(fresh.code, 0) << fresh.output;
  EXPECT_NE(fresh.output.find("2 cases, 2 run, 0 resumed"), std::string::npos) << fresh.output;
  const auto t1_fresh = fs::last_write_time(s1);
  std::string interrupted = test::read_file(s0);
  const auto at = interrupted.find("\"exit\": \"ok\"");
  ASSERT_NE(at, std::string::npos);
  interrupted.replace(at, 12, "\"exit\": \"interrupted\"");
  std::ofstream(s0) << interrupted;
  const auto rerun = run_ignis(args, dir + ".log");
  EXPECT_NE(rerun.output.find("2 cases, 1 run, 1 resumed"), std::string::npos) << rerun.output;
  EXPECT_EQ(fs::last_write_time(s1), t1_fresh);
}

TEST(Sweep, AnotherSweepsDirectoryIsRefusedUnlessOverwrite) {
  const std::string dir = test::fresh_dir("sweep_other");
  const auto a =
      run_ignis(cat({"sweep", kDeck, "--vary", "flyer.velocity_km_s=2:2:1", "--out", dir}, kTiny),
                dir + ".log");
  ASSERT_EQ(a.code, 0) << a.output;
  ASSERT_EQ(case_dirs(dir).size(), 1u);
  const auto b =
      cat({"sweep", kDeck, "--vary", "flyer.velocity_km_s=1.5:1.5:1", "--out", dir}, kTiny);
  const auto refused = run_ignis(b, dir + ".log");
  EXPECT_EQ(refused.code, 64) << refused.output;
  EXPECT_NE(refused.output.find("holds a different sweep"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("--overwrite"), std::string::npos) << refused.output;
  EXPECT_EQ(case_dirs(dir), std::vector<std::string>{"case-0000_flyer.velocity_km_s=2"});

  const auto replaced = run_ignis(cat(b, {"--overwrite"}), dir + ".log");
  EXPECT_EQ(replaced.code, 0) << replaced.output;
  EXPECT_EQ(case_dirs(dir), std::vector<std::string>{"case-0000_flyer.velocity_km_s=1.5"});
  EXPECT_NE(test::read_file(dir + "/sweep.csv").find("\n1.5,"), std::string::npos);

  // A directory of other files is not taken either.
  const std::string other = test::fresh_dir("sweep_not_a_sweep");
  fs::create_directories(other);
  std::ofstream(other + "/notes.txt") << "mine\n";
  const auto r = run_ignis(
      cat({"sweep", kDeck, "--vary", "flyer.velocity_km_s=1.5:1.5:1", "--out", other}, kTiny),
      other + ".log");
  EXPECT_EQ(r.code, 64) << r.output;
  EXPECT_TRUE(fs::exists(other + "/notes.txt"));
}

// Kills a sweep the test started if the test ends early (its cases then get SIGTERM).
struct KillOnExit {
  pid_t pid;  // 0 once reaped
  ~KillOnExit() {
    if (pid > 0 && kill(pid, SIGKILL) == 0) waitpid(pid, nullptr, 0);
  }
};

// Case 0 ends in milliseconds; case 1 runs for many seconds; case 2 must never start.
std::vector<std::string> slow_sweep(const std::string& dir) {
  return {"sweep", kDeck, "--vary", "time.end_us=0.02:20.02:10", "--jobs", "1",
          "--set", "resolution.d_over_dx=40", "--set", "output.snapshots=false",
          "--out", dir};
}

TEST(Sweep, SigtermEndsTheCasesAndKeepsTheFinishedOnes) {
  const std::string dir = test::fresh_dir("sweep_sigterm");
  const std::string log = dir + ".log";
  const pid_t sweep = start_ignis(slow_sweep(dir), log);
  KillOnExit guard{sweep};
  // Case 0 has been reported, and case 1 is running.
  ASSERT_TRUE(wait_until(20, [&] {
    return test::read_file(log).find("[1/3]") != std::string::npos &&
           processes_mentioning(dir + "/case-0001").size() == 1;
  })) << test::read_file(log);
  // The same sweep started again meanwhile finds the directory locked.
  const auto twice = run_ignis(slow_sweep(dir), dir + ".twice.log");
  EXPECT_EQ(twice.code, 1) << twice.output;
  EXPECT_NE(twice.output.find("another sweep is running"), std::string::npos) << twice.output;
  kill(sweep, SIGTERM);
  const int status = wait_for(sweep, 20);
  guard.pid = 0;
  ASSERT_TRUE(status >= 0 && WIFEXITED(status)) << test::read_file(log);
  EXPECT_EQ(WEXITSTATUS(status), 2) << test::read_file(log);
  EXPECT_TRUE(processes_mentioning(dir + "/case-").empty());  // the case was ended, not orphaned
  ASSERT_TRUE(fs::exists(dir + "/sweep.csv")) << test::read_file(log);
  EXPECT_EQ(data_rows(dir + "/sweep.csv"), 1u) << test::read_file(dir + "/sweep.csv");
  EXPECT_NE(test::read_file(dir + "/sweep.csv").find("\n0.02,"), std::string::npos);
  // Case 2 never started: no log of it (its child would have opened one).
  for (const auto& e : fs::directory_iterator(dir + "/logs"))
    EXPECT_NE(e.path().filename().string().rfind("case-0002", 0), 0u) << e.path();
  EXPECT_FALSE(fs::exists(dir + "/case-0002_time.end_us=20.02"));
  EXPECT_NE(test::read_file(log).find("interrupted"), std::string::npos) << test::read_file(log);
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".tmp");
}

TEST(Sweep, KillingTheSweepEndsItsCases) {
  const std::string dir = test::fresh_dir("sweep_sigkill");
  const pid_t sweep = start_ignis(slow_sweep(dir), dir + ".log");
  KillOnExit guard{sweep};
  ASSERT_TRUE(wait_until(20, [&] { return processes_mentioning(dir + "/case-0001").size() == 1; }));
  kill(sweep, SIGKILL);
  wait_for(sweep, 10);
  guard.pid = 0;
  EXPECT_TRUE(wait_until(10, [&] { return processes_mentioning(dir + "/case-").empty(); }));
}

TEST(Sweep, SigtermOfACriticalSearchKeepsItsBracket) {
  const std::string dir = test::fresh_dir("sweep_critical_sigterm");
  const std::string log = dir + ".log";
  const pid_t sweep = start_ignis(
      {"sweep", std::string(IGNIS_SOURCE_DIR) + "/examples/1d/flyer_reactive.toml", "--critical",
       "flyer.velocity_km_s=1.5:2.6", "--tol", "1e-6", "--jobs", "2", "--set",
       "resolution.d_over_dx=10", "--set", "output.snapshots=false", "--out", dir},
      log);
  KillOnExit guard{sweep};
  // lo and hi have run: the bracket exists.
  ASSERT_TRUE(wait_until(20, [&] { return test::read_file(log).find("[2/2]") != std::string::npos; }))
      << test::read_file(log);
  kill(sweep, SIGTERM);
  const int status = wait_for(sweep, 20);
  guard.pid = 0;
  ASSERT_TRUE(status >= 0 && WIFEXITED(status)) << test::read_file(log);
  EXPECT_EQ(WEXITSTATUS(status), 2) << test::read_file(log);
  const auto j = io::Json::parse(test::read_file(dir + "/critical.json"), "critical.json");
  EXPECT_TRUE(j.at("interrupted").boolean());
  EXPECT_GE(j.at("lo").number(), 1.5);
  EXPECT_LE(j.at("hi").number(), 2.6);
  EXPECT_LT(j.at("lo").number(), j.at("hi").number());
  EXPECT_GE(data_rows(dir + "/sweep.csv"), 2u);
  EXPECT_EQ(static_cast<double>(data_rows(dir + "/sweep.csv")), j.at("runs").number());
}

// --launcher: every case's child is the launcher's command line followed by `ignis run ...`.
TEST(Sweep, CaseArgvStartsWithTheLauncher) {
  SweepOptions opt;
  opt.deck = "d.toml";
  opt.sets = {"a=1"};
  const auto plain = case_argv(opt, "k", 1.5, "out/case", false);
  opt.launcher = {"srun", "-n", "64", "--exclusive"};
  const auto launched = case_argv(opt, "k", 1.5, "out/case", false, "/opt/ignis/bin/ignis");
  ASSERT_EQ(launched.size(), plain.size() + 4);
  EXPECT_EQ(std::vector<std::string>(launched.begin(), launched.begin() + 5),
            (std::vector<std::string>{"srun", "-n", "64", "--exclusive", "/opt/ignis/bin/ignis"}));
  EXPECT_EQ(std::vector<std::string>(launched.begin() + 5, launched.end()),
            std::vector<std::string>(plain.begin() + 1, plain.end()));
}

TEST(Sweep, LauncherIsSplitOnWhitespaceAndResolvedOnPath) {
  EXPECT_EQ(parse_launcher("  mpirun\t-np 2\n --oversubscribe "),
            (std::vector<std::string>{"mpirun", "-np", "2", "--oversubscribe"}));
  for (const std::string bad : {"", " ", " \t\n "}) {
    const std::string e = usage_error([&] { parse_launcher(bad); });
    EXPECT_NE(e.find("--launcher"), std::string::npos) << e;
    EXPECT_NE(e.find("expected a program"), std::string::npos) << e;
  }
  EXPECT_EQ(resolve_launcher({}), "");
  EXPECT_EQ(resolve_launcher({"/bin/sh", "-c"}), "/bin/sh");
  const std::string sh = resolve_launcher({"sh"});
  EXPECT_TRUE(sh.size() > 3 && sh.compare(sh.size() - 3, 3, "/sh") == 0) << sh;
  const std::string missing = usage_error([] { resolve_launcher({"ignis-no-such-launcher", "-n", "2"}); });
  EXPECT_NE(missing.find("--launcher 'ignis-no-such-launcher -n 2'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("not found on PATH"), std::string::npos) << missing;
  EXPECT_NE(usage_error([] { resolve_launcher({"/"}); }).find("not an executable file"),
            std::string::npos);
}

namespace {

const std::string kReactive = std::string(IGNIS_SOURCE_DIR) + "/examples/1d/flyer_reactive.toml";
const std::vector<std::string> kReactiveSets = {"resolution.d_over_dx=10", "output.snapshots=false"};

// A small --critical search: lo and hi, one round of two points, two checks (six cheap 1D runs).
std::vector<std::string> small_critical(const std::string& dir) {
  std::vector<std::string> args = {"sweep", kReactive, "--critical", "flyer.velocity_km_s=1.5:2.6",
                                   "--tol", "0.4", "--jobs", "2", "--check", "2", "--out", dir};
  for (const auto& s : kReactiveSets) args.insert(args.end(), {"--set", s});
  return args;
}

// A launcher standing in for srun: it appends its arguments to `record` (each in brackets, a
// case's in one line written at once), drops its own "-n N" and execs the rest.
std::string write_launcher(const std::string& dir, const std::string& record) {
  fs::create_directories(dir);
  const std::string path = dir + "/launch.sh";
  std::ofstream(path) << "#!/bin/sh\n"
                      << "line=\n"
                      << "for a in \"$@\"; do line=\"$line[$a]\"; done\n"
                      << "printf '%s\\n' \"$line\" >> '" << record << "'\n"
                      << "[ \"$1\" = -n ] && shift 2\n"
                      << "exec \"$@\"\n";
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  return path;
}

std::string bracketed(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& a : argv) line += "[" + a + "]";
  return line;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// sweep.csv without its wall_s column, the one figure two runs of a case do not share.
std::string csv_without_wall(const std::string& path) {
  std::string out;
  for (const auto& line : lines_of(path)) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
    if (cells.size() > 5) cells.erase(cells.begin() + 5);
    for (const auto& c : cells) out += c + ",";
    out += "\n";
  }
  return out;
}

}  // namespace

TEST(Sweep, LauncherStartsEveryCaseAndChangesNoResult) {
  const std::string plain = test::fresh_dir("sweep_plain");
  const std::string launched = test::fresh_dir("sweep_launched");
  const std::string tool = test::fresh_dir("sweep_launcher_tool");
  const std::string record = tool + "/argv.txt";
  const std::string script = write_launcher(tool, record);

  const auto a = run_ignis(small_critical(plain), plain + ".log");
  ASSERT_EQ(a.code, 0) << a.output;
  const auto b = run_ignis(cat(small_critical(launched), {"--launcher", " " + script + "\t-n  2 "}),
                           launched + ".log");
  ASSERT_EQ(b.code, 0) << b.output;

  // The same search: the same bracket, runs and checks, and the same figures for every run.
  EXPECT_EQ(test::read_file(launched + "/critical.json"), test::read_file(plain + "/critical.json"));
  EXPECT_EQ(csv_without_wall(launched + "/sweep.csv"), csv_without_wall(plain + "/sweep.csv"));
  const std::size_t runs = data_rows(launched + "/sweep.csv");
  EXPECT_GE(runs, 6u);

  // Every case was started by the launcher, once, with the launcher's words, then this ignis
  // binary by its path and the case's `run` arguments.
  SweepOptions opt;
  opt.deck = kReactive;
  opt.sets = kReactiveSets;
  opt.launcher = {script, "-n", "2"};
  std::multiset<std::string> expected;
  for (const auto& name : case_dirs(launched)) {
    const double v = std::stod(name.substr(name.find('=') + 1));
    auto argv = case_argv(opt, "flyer.velocity_km_s", v, launched + "/" + name, false,
                          fs::canonical(IGNIS_BINARY).string());
    argv.erase(argv.begin());  // the script's $@ lacks its own name
    expected.insert(bracketed(argv));
  }
  const auto recorded = lines_of(record);
  EXPECT_EQ(expected.size(), runs);
  EXPECT_EQ(std::multiset<std::string>(recorded.begin(), recorded.end()), expected);

  // sweep.json records the launcher, which is not the sweep's identity: the search resumed
  // in the plain sweep's directory through the launcher is the same sweep, every case
  // resumed (the launcher starts none), and the record is this run's launcher.
  EXPECT_NE(test::read_file(launched + "/sweep.json").find("\"" + script + "\""), std::string::npos)
      << test::read_file(launched + "/sweep.json");
  EXPECT_EQ(test::read_file(plain + "/sweep.json").find(script), std::string::npos);
  const std::string critical = test::read_file(plain + "/critical.json");
  const auto c = run_ignis(cat(small_critical(plain), {"--launcher", script + " -n 2"}), plain + ".log");
  ASSERT_EQ(c.code, 0) << c.output;
  EXPECT_EQ(lines_of(record).size(), runs) << c.output;
  EXPECT_EQ(test::read_file(plain + "/critical.json"), critical);
  EXPECT_NE(test::read_file(plain + "/sweep.json").find("\"" + script + "\""), std::string::npos);
}

TEST(Sweep, BadLauncherExits64BeforeAnyCase) {
  const std::string dir = test::fresh_dir("sweep_bad_launcher");
  const std::string tool = test::fresh_dir("sweep_bad_launcher_tool");
  fs::create_directories(tool);
  const std::string not_executable = tool + "/launch.sh";
  std::ofstream(not_executable) << "#!/bin/sh\nexec \"$@\"\n";
  fs::permissions(not_executable, fs::perms::owner_read | fs::perms::owner_write);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "expected a program"},
      {" \t ", "expected a program"},
      {"ignis-no-such-launcher -n 2", "not found on PATH"},
      {not_executable + " -n 2", "not an executable file"},
      {tool, "not an executable file"},  // a directory
  };
  for (const auto& [launcher, why] : cases) {
    for (const auto& mode : {std::vector<std::string>{"--vary", "flyer.velocity_km_s=2:2.5:0.5"},
                             std::vector<std::string>{"--critical", "flyer.velocity_km_s=1.5:2.6"}}) {
      const auto r = run_ignis(cat(cat({"sweep", kDeck, "--out", dir, "--launcher", launcher}, mode), kTiny),
                               dir + ".log");
      EXPECT_EQ(r.code, 64) << "'" << launcher << "': " << r.output;
      EXPECT_NE(r.output.find("--launcher"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("expected"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find(why), std::string::npos) << r.output;
      EXPECT_FALSE(fs::exists(dir)) << "'" << launcher << "': " << r.output;
    }
  }
}
