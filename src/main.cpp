// ignis: the command line of DESIGN.md.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <sstream>
#include <filesystem>
#include <thread>

#include "parallel/session.hpp"
#include "src/deck/config.hpp"
#include "src/deck/deck.hpp"
#include "src/deck/schema.hpp"
#include "src/diagnostics/compare.hpp"
#include "src/driver/estimate.hpp"
#include "src/driver/interrupt.hpp"
#include "src/driver/run.hpp"
#include "src/driver/sweep.hpp"
#include "src/io/json.hpp"
#include "src/io/run_directory.hpp"

namespace {

std::string default_out_dir(const std::string& deck_path) {
  return "runs/" + std::filesystem::path(deck_path).stem().string();
}

// "key=a:b[:c]" -> key and the numbers; a malformed range is a usage error (exit 64). The
// numbers' values (finite, ordered, the count) are checked by the sweep itself.
std::pair<std::string, std::vector<double>> parse_range(const std::string& flag,
                                                        const std::string& text, std::size_t n) {
  const std::string expected = flag + ": expected key=" + (n == 3 ? "a:b:step" : "lo:hi");
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ignis::UsageError(expected + ", got '" + text + "'");
  std::vector<double> xs;
  std::stringstream in(text.substr(eq + 1));
  std::string part;
  while (std::getline(in, part, ':')) {
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0')
      throw ignis::UsageError(flag + ": '" + part + "' is not a number in '" + text + "'");
    xs.push_back(x);
  }
  if (xs.size() != n || text.back() == ':') throw ignis::UsageError(expected + ", got '" + text + "'");
  return {text.substr(0, eq), xs};
}

int compare_command(const std::vector<std::string>& dirs, double P_trig, double t_end,
                    double ref_filter_ns, const std::string& json_path) {
  using namespace ignis::diagnostics;
  const std::string ref_dir = dirs.back();
  const GaugeTable ref =
      ref_filter_ns > 0
          ? filter_post_shock(read_gauges_csv(ref_dir + "/gauges.csv"), ref_filter_ns * 1e-3, P_trig)
          : read_run_gauges(ref_dir);
  const CompareOptions opt{P_trig, t_end};
  std::vector<RunError> errors;
  ignis::io::Json out(ignis::io::Json::Object{});
  out.set("reference", ref_dir);
  out.set("P_trig_GPa", P_trig);
  out.set("t_end_us", t_end);
  out.set("ref_filter_ns", ref_filter_ns);
  ignis::io::Json::Array runs;
  for (std::size_t r = 0; r + 1 < dirs.size(); ++r) {
    const RunError e = compare_runs(read_run_gauges(dirs[r]), ref, opt);
    fmt::print("{}\n  {:>8} {:>10} {:>10} {:>10} {:>10} {:>10}\n", dirs[r], "gauge_mm", "e_a",
               "e_M", "dt_ns", "t_s_us", "P_max");
    ignis::io::Json run(ignis::io::Json::Object{});
    run.set("run", dirs[r]);
    ignis::io::Json::Array gauges;
    for (const auto& g : e.gauges) {
      fmt::print("  {:>8} {:>10.4f} {:>10.4f} {:>10.3f} {:>10.5f} {:>10.4f}\n", g.name, g.e_a,
                 g.e_M, g.dt * 1e3, g.t_test, g.P_max_test);
      ignis::io::Json gj(ignis::io::Json::Object{});
      gj.set("gauge_mm", g.name);
      gj.set("e_a", g.e_a);
      gj.set("e_M", g.e_M);
      gj.set("dt_us", g.dt);
      gj.set("t_s_us", g.t_test);
      gj.set("t_s_ref_us", g.t_ref);
      gauges.push_back(std::move(gj));
    }
    fmt::print("  E_a = {:.5f}  E_M = {:.5f}  Delta_T = {:.4f} ns\n", e.E_a, e.E_M,
               e.Delta_T * 1e3);
    run.set("gauges", ignis::io::Json(std::move(gauges)));
    run.set("E_a", e.E_a);
    run.set("E_M", e.E_M);
    run.set("Delta_T_us", e.Delta_T);
    runs.push_back(std::move(run));
    errors.push_back(e);
  }
  if (errors.size() > 1) {
    const std::vector<double> eS = combined_error(errors);
    fmt::print("e_S over the set (Eqs. 3.8-3.11):\n");
    for (std::size_t r = 0; r < eS.size(); ++r) {
      fmt::print("  {:<40} {:.4f}\n", dirs[r], eS[r]);
      runs[r].set("e_S", eS[r]);
    }
  }
  out.set("runs", ignis::io::Json(std::move(runs)));
  if (!json_path.empty()) {
    std::FILE* f = std::fopen(json_path.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + json_path);
    std::fputs(out.dump().c_str(), f);
    std::fclose(f);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ignis: SPH simulation of thin-flyer shock initiation of explosives"};
  app.require_subcommand(1);

  std::string deck_path, out_dir;
  std::vector<std::string> sets;
  auto* run = app.add_subcommand("run", "run one simulation");
  run->add_option("deck", deck_path, "the TOML deck")->required();
  // One key=value per --set (allow_extra_args(false)), so `run --set a=1 DECK` leaves DECK
  // to the positional; repeat --set for more keys.
  run->add_option("--set", sets, "override a deck key: key=value (repeatable)")
      ->allow_extra_args(false);
  auto* out_opt = run->add_option("--out", out_dir, "run directory (default runs/<deck name>)");
  ignis::RunOptions run_options;
  std::string restart_dir;
  auto* overwrite_opt = run->add_flag("--overwrite", run_options.overwrite,
                                      "clear a run directory that holds another run first");
  run->add_option("--restart", restart_dir,
                  "continue the run of this directory from its checkpoint (same deck)")
      ->excludes(out_opt)
      ->excludes(overwrite_opt);
  run->add_flag("--force", run_options.force,
                "run even where the estimate exceeds the free memory or disk");

  auto* info = app.add_subcommand("info", "validate a deck; print particles, h, dt, steps, memory");
  info->add_option("deck", deck_path, "the TOML deck")->required();
  info->add_option("--set", sets, "override a deck key: key=value (repeatable)")
      ->allow_extra_args(false);

  std::string vary, critical, criterion = "detonates";
  double tol = 0.01;
  int jobs = std::max(1u, std::thread::hardware_concurrency());
  int check_points = 4;
  auto* sweep = app.add_subcommand("sweep", "many runs with one key varied; critical-value search");
  sweep->add_option("deck", deck_path, "the TOML deck")->required();
  auto* vary_opt = sweep->add_option("--vary", vary, "key=a:b:step: run every value");
  auto* crit_opt = sweep->add_option("--critical", critical,
                                     "key=lo:hi: bisect for the critical value (lo fails, hi passes)");
  vary_opt->excludes(crit_opt);
  sweep->add_option("--tol", tol, "bracket width that ends --critical")->capture_default_str();
  sweep->add_option("--criterion", criterion, "detonates (f_d > 0) or within_L0 (f_d >= 1)")
      ->capture_default_str();
  sweep->add_option("--check", check_points,
                    "--critical: runs beside the final bracket that check the outcome is "
                    "monotonic (half above, half below, 2 tol apart)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sweep->add_option("--jobs", jobs, "cases run at once (default: the cores)")
      ->check(CLI::PositiveNumber);
  sweep->add_option("--set", sets, "override a deck key in every case: key=value (repeatable)")
      ->allow_extra_args(false);
  sweep->add_option("--out", out_dir, "sweep directory (default runs/sweep-<deck name>)");
  bool sweep_overwrite = false;
  sweep->add_flag("--overwrite", sweep_overwrite,
                  "the directory holds another sweep: remove its cases and run this one (without "
                  "it such a directory is refused; the same sweep resumes)");
  std::string launcher;
  auto* launcher_opt = sweep->add_option(
      "--launcher", launcher,
      "\"PROGRAM ARGS...\": start every case as PROGRAM ARGS... ignis run ... (split on "
      "whitespace), e.g. \"srun -n 64 --exclusive\" for one job step per case; the case's exit "
      "code is the launcher's");

  auto* keys = app.add_subcommand("keys", "print the deck reference (every key) as a Markdown table");

  std::vector<std::string> dirs;
  double P_trig = 1.0, t_end = 0.4, ref_filter_ns = 0.0;
  std::string json_path;
  auto* compare = app.add_subcommand(
      "compare", "gauge error indicators (Eqs. 3.1-3.11) of runs against a reference run");
  compare->add_option("dirs", dirs, "RUN_DIR [RUN_DIR...] REF_DIR (the last is the reference)")
      ->required()
      ->expected(2, -1);
  compare->add_option("--p-trig", P_trig, "arrival threshold P_trig (GPa)")->capture_default_str();
  compare->add_option("--t-end", t_end, "end of the e_a window (us)")->capture_default_str();
  compare->add_option("--ref-filter-ns", ref_filter_ns,
                      "moving average of the reference after the shock (ns; 0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  compare->add_option("--json", json_path, "also write the figures as JSON to this file");

  // A usage error exits 64 (EX_USAGE, as an invalid deck does) with CLI11's message, not
  // CLI11's own codes 105-114; --help and the like still print and exit 0.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help, or the error to stderr
    return code == static_cast<int>(CLI::ExitCodes::Success) ? 0 : 64;
  }
  try {
    if (*run) {
      const auto deck = ignis::deck::Deck::load(deck_path, sets);
      run_options.restart = !restart_dir.empty();
      const std::string dir = run_options.restart ? restart_dir
                              : out_dir.empty()   ? default_out_dir(deck_path)
                                                  : out_dir;
      ignis::install_stop_handlers();
      const auto outcome = ignis::run_simulation(deck, dir, stderr, run_options);
      if (!ignis::parallel::launched_world().root()) return outcome.exit_code;
      fmt::print("{}: {} steps in {:.2f} s, exit: {}\n{}", dir, outcome.steps, outcome.wall_s,
                 outcome.exit, outcome.report);
      return outcome.exit_code;
    }
    if (*info) {
      fmt::print("{}", ignis::describe_run(ignis::deck::Deck::load(deck_path, sets)));
      return 0;
    }
    if (*sweep) {
      if (vary.empty() == critical.empty())
        throw ignis::UsageError("sweep: give one of --vary key=a:b:step or --critical key=lo:hi");
      // The sweep checks the range and the deck before any case starts.
      ignis::SweepOptions opt{deck_path, sets,
                              out_dir.empty() ? "runs/sweep-" + std::filesystem::path(deck_path).stem().string()
                                              : out_dir,
                              jobs, check_points, sweep_overwrite, {}};
      if (launcher_opt->count() > 0) opt.launcher = ignis::parse_launcher(launcher);
      if (!vary.empty()) {
        const auto [key, r] = parse_range("--vary", vary, 3);
        return ignis::sweep_vary(opt, key, r[0], r[1], r[2]);
      }
      const auto [key, r] = parse_range("--critical", critical, 2);
      return ignis::sweep_critical(opt, key, r[0], r[1], tol, ignis::parse_criterion(criterion));
    }
    if (*keys) {
      fmt::print("{}", ignis::deck::reference_table());
      return 0;
    }
    if (*compare) return compare_command(dirs, P_trig, t_end, ref_filter_ns, json_path);
  } catch (const ignis::deck::DeckError& e) {
    if (!ignis::parallel::launched_world().root()) return 64;  // every rank fails alike: one says why
    fmt::print(stderr, "ignis: {}\n", e.what());
    return 64;
  } catch (const ignis::io::DirectoryRefusal& e) {
    if (!ignis::parallel::launched_world().root()) return 64;
    fmt::print(stderr, "ignis: {}\n", e.what());
    return 64;
  } catch (const ignis::io::OutputError& e) {
    fmt::print(stderr, "ignis: {}\n", e.what());
    return 2;
  } catch (const ignis::ResourceRefusal& e) {
    if (!ignis::parallel::launched_world().root()) return 3;
    fmt::print(stderr, "ignis: refused: {}\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "ignis: {}\n", e.what());
    return 1;
  }
  return 0;
}
