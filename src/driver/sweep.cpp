#include "src/driver/sweep.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "src/io/json.hpp"

extern char** environ;

namespace ignis {
namespace {

std::string case_name(const std::string& key, double value) {
  return fmt::format("{}={:.6g}", key, value);
}

// The running binary itself: /proc/self/exe stays valid even when the file is rebuilt or
// removed during a long sweep, and every case then runs the same code as the sweep.
std::string self_executable() {
  if (!std::filesystem::exists("/proc/self/exe"))
    throw std::runtime_error("sweep: cannot find the ignis executable (/proc/self/exe)");
  return "/proc/self/exe";
}

pid_t spawn_case(const std::string& exe, const SweepOptions& opt, const std::string& key,
                 double value, const std::string& dir) {
  std::vector<std::string> args = {"ignis", "run", opt.deck, "--out", dir};
  for (const auto& s : opt.sets) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), {"--set", fmt::format("{}={:.17g}", key, value)});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::filesystem::create_directories(opt.out + "/logs");
  const std::string log = opt.out + "/logs/" + case_name(key, value) + ".txt";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("sweep: cannot start " + exe);
  return pid;
}

CaseResult read_result(double value, const std::string& dir, int exit_code) {
  CaseResult r;
  r.value = value;
  r.dir = dir;
  r.exit_code = exit_code;
  std::ifstream in(dir + "/summary.json");
  if (!in) {
    r.exit = fmt::format("no summary.json (exit code {}; see the case's log)", exit_code);
    return r;
  }
  std::stringstream text;
  text << in.rdbuf();
  const io::Json s = io::Json::parse(text.str(), dir + "/summary.json");
  r.exit = s.at("exit").string();
  r.wall_s = s.at("wall_s").number();
  r.has_reaction = !s.at("f_d").is_null();
  if (r.has_reaction) {
    r.f_d = s.at("f_d").number();
    r.max_F = s.at("max_F").number();
    r.detonated = s.at("detonated").boolean();
    r.L_run_mm = s.at("L_run_mm").is_null() ? -1.0 : s.at("L_run_mm").number();
  }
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
  std::ofstream out(path);
  out << key << ",f_d,max_F,detonated,L_run_mm,wall_s,exit\n";
  for (const auto& r : rows) {
    auto num = [&](double v) { return r.has_reaction ? fmt::format("{:.6g}", v) : std::string(); };
    out << fmt::format("{:.6g},{},{},{},{},{:.3f},\"{}\"\n", r.value, num(r.f_d), num(r.max_F),
                       r.has_reaction ? (r.detonated ? "true" : "false") : "",
                       r.has_reaction && r.L_run_mm >= 0 ? fmt::format("{:.6g}", r.L_run_mm) : "",
                       r.wall_s, r.exit_code == 0 ? "ok" : "failed");
  }
}

}  // namespace

Criterion parse_criterion(const std::string& name) {
  if (name == "detonates") return Criterion::detonates;
  if (name == "within_L0") return Criterion::within_L0;
  throw std::invalid_argument("--criterion: expected one of detonates, within_L0, got '" + name + "'");
}

std::string criterion_name(Criterion c) {
  return c == Criterion::detonates ? "detonates (f_d > 0)" : "within_L0 (f_d >= 1)";
}

std::vector<CaseResult> run_cases(const SweepOptions& opt, const std::string& key,
                                  const std::vector<double>& values) {
  const std::string exe = self_executable();
  std::vector<CaseResult> results(values.size());
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0;
  while (done < values.size()) {
    while (next < values.size() && static_cast<int>(running.size()) < opt.jobs) {
      const std::string dir = opt.out + "/" + case_name(key, values[next]);
      running[spawn_case(exe, opt, key, values[next], dir)] = next;
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("sweep: waitpid failed");
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t k = it->second;
    running.erase(it);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    results[k] = read_result(values[k], opt.out + "/" + case_name(key, values[k]), code);
    ++done;
    fmt::print("[{}/{}] {} = {:.6g}: {} ({:.1f} s)\n", done, values.size(), key, values[k],
               describe(results[k]), results[k].wall_s);
    std::fflush(stdout);
  }
  return results;
}

int sweep_vary(const SweepOptions& opt, const std::string& key, double a, double b, double step) {
  if (!(step > 0) || b < a)
    throw std::invalid_argument(fmt::format("--vary {}: expected a:b:step with b >= a and step > 0",
                                            key));
  std::vector<double> values;
  const long n = std::lround(std::floor((b - a) / step + 1e-9));
  for (long k = 0; k <= n; ++k) values.push_back(a + static_cast<double>(k) * step);
  std::filesystem::create_directories(opt.out);
  const auto results = run_cases(opt, key, values);
  write_csv(opt.out + "/sweep.csv", key, results);
  fmt::print("{}/sweep.csv: {} runs\n", opt.out, results.size());
  const bool all_ok = std::all_of(results.begin(), results.end(),
                                  [](const CaseResult& r) { return r.exit_code == 0; });
  return all_ok ? 0 : 2;
}

int sweep_critical(const SweepOptions& opt, const std::string& key, double lo, double hi,
                   double tol, Criterion criterion) {
  if (!(hi > lo) || !(tol > 0))
    throw std::invalid_argument(fmt::format("--critical {}: expected lo:hi with hi > lo, tol > 0",
                                            key));
  std::filesystem::create_directories(opt.out);
  auto passes = [criterion](const CaseResult& r) {
    if (r.exit_code != 0) throw std::runtime_error("sweep: a case failed: " + r.exit + " (" + r.dir + ")");
    if (!r.has_reaction)
      throw std::runtime_error("sweep --critical needs a reactive deck (reaction.enabled = true)");
    return criterion == Criterion::detonates ? r.f_d > 0 : r.f_d >= 1;
  };
  std::vector<CaseResult> all = run_cases(opt, key, {lo, hi});
  bool monotonic = true;
  if (passes(all[0]) || !passes(all[1]))
    throw std::runtime_error(fmt::format(
        "sweep --critical: {} = {:g} must fail and {:g} must pass the criterion {}; got {} and {}",
        key, lo, hi, criterion_name(criterion), describe(all[0]), describe(all[1])));
  while (hi - lo > tol) {
    // jobs interior points per round shrink the bracket by jobs + 1.
    const int k = std::max(1, opt.jobs);
    std::vector<double> points;
    for (int j = 1; j <= k; ++j) points.push_back(lo + (hi - lo) * j / (k + 1));
    const auto round = run_cases(opt, key, points);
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
  std::vector<double> checks;
  for (int k = 1; k <= (opt.check_points + 1) / 2; ++k) checks.push_back(hi + 2.0 * k * tol);
  for (int k = 1; k <= opt.check_points / 2; ++k) checks.push_back(lo - 2.0 * k * tol);
  std::vector<std::string> offenders;
  if (!checks.empty()) {
    const auto round = run_cases(opt, key, checks);
    all.insert(all.end(), round.begin(), round.end());
    for (const auto& r : round)
      if (passes(r) != (r.value > hi)) offenders.push_back(fmt::format("{:g} {}", r.value, passes(r) ? "passes" : "fails"));
  }
  for (const auto& r : all)
    if (r.value > hi && !passes(r)) offenders.push_back(fmt::format("{:g} fails", r.value));
  std::sort(offenders.begin(), offenders.end());
  offenders.erase(std::unique(offenders.begin(), offenders.end()), offenders.end());
  monotonic = monotonic && offenders.empty();
  std::sort(all.begin(), all.end(), [](const CaseResult& a, const CaseResult& b) { return a.value < b.value; });
  write_csv(opt.out + "/sweep.csv", key, all);
  io::Json j(io::Json::Object{});
  j.set("key", key);
  j.set("lo", lo);
  j.set("hi", hi);
  j.set("critical", 0.5 * (lo + hi));
  j.set("criterion", criterion_name(criterion));
  j.set("tol", tol);
  j.set("runs", static_cast<long>(all.size()));
  j.set("monotonic", monotonic);
  io::Json::Array off;
  for (const auto& o : offenders) off.emplace_back(o);
  j.set("not_monotonic_at", io::Json(std::move(off)));
  j.set("check_points", static_cast<long>(checks.size()));
  std::ofstream(opt.out + "/critical.json") << j.dump();
  fmt::print("critical {} = {:.4f} (bracket {:.4f} .. {:.4f}, {} runs, criterion {}){}\n", key,
             0.5 * (lo + hi), lo, hi, all.size(), criterion_name(criterion),
             monotonic ? fmt::format(", monotonic over {} checks beside the bracket", checks.size())
                       : " -- outcome NOT monotonic in the key: see critical.json and sweep.csv");
  return 0;
}

}  // namespace ignis
