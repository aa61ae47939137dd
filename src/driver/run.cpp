#include "src/driver/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include <omp.h>

#include <csignal>
#include <filesystem>
#include <functional>

#include "src/deck/config.hpp"
#include "src/diagnostics/compare.hpp"
#include "parallel/session.hpp"
#include "src/driver/checkpoint.hpp"
#include "src/driver/estimate.hpp"
#include "src/driver/interrupt.hpp"
#include "src/driver/moving_domain.hpp"
#include "src/driver/observers.hpp"
#include "src/driver/resolution_stage.hpp"
#include "src/driver/simulation.hpp"
#include "src/io/run_directory.hpp"
#include "src/io/summary.hpp"
#include "src/scene/make_scene.hpp"

namespace ignis {
namespace {

struct Totals {
  double mass = 0, momentum = 0, energy = 0, kinetic = 0;  // momentum along the flyer's path
};

template <int D>
Totals totals(const sph::ParticleSet<D>& p, const parallel::Comm& comm) {
  Totals t;
  for (std::size_t a = 0; a < p.n_real; ++a) {
    const double ke = 0.5 * p.m[a] * p.v[a].squaredNorm();
    t.mass += p.m[a];
    t.momentum += p.m[a] * p.v[a][0];
    t.kinetic += ke;
    t.energy += ke + p.m[a] * p.e[a];
  }
  if (!comm.distributed()) return t;
  std::vector<double> v{t.mass, t.momentum, t.energy, t.kinetic};
  comm.sum(v);
  return {v[0], v[1], v[2], v[3]};
}

// A distributed run's step that only the first rank takes (the run directory, writing a
// checkpoint): its failure becomes every rank's, as the same kind of error, so that all
// exit alike and none waits for the others.
template <class F>
void on_first_rank(const parallel::Comm& comm, F&& f) {
  if (!comm.distributed()) return f();
  int kind = 0;
  std::string what;
  std::exception_ptr error;
  if (comm.root()) {
    try {
      f();
    } catch (const deck::DeckError& e) {
      kind = 1, what = e.what(), error = std::current_exception();
    } catch (const io::DirectoryRefusal& e) {
      kind = 2, what = e.what(), error = std::current_exception();
    } catch (const io::OutputError& e) {
      kind = 3, what = e.what(), error = std::current_exception();
    } catch (const ResourceRefusal& e) {
      kind = 4, what = e.what(), error = std::current_exception();
    } catch (const std::exception& e) {
      kind = 5, what = e.what(), error = std::current_exception();
    }
  }
  kind = static_cast<int>(comm.max(static_cast<long>(kind)));
  what = comm.broadcast(what, 0);
  if (error) std::rethrow_exception(error);
  switch (kind) {
    case 0: return;
    case 1: throw deck::DeckError(what);
    case 2: throw io::DirectoryRefusal(what);
    case 3: throw io::OutputError(what);
    case 4: throw ResourceRefusal(what);
    default: throw std::runtime_error(what);
  }
}

// What a distributed run cannot do yet, refused before it starts.
void check_distributable(const RunConfig& cfg) {
  auto refuse = [](const std::string& what) {
    throw deck::DeckError("a distributed run (more than one rank) " + what + ": run it on one rank");
  };
  if (cfg.scene.dimension == 1)
    refuse("is 2D or 3D (a 1D run's 10^3-10^4 particles take seconds on one core; spread a 1D "
           "study's cases with ignis sweep --jobs or --launcher)");
  if (cfg.coarsen_burnt || cfg.quiet_pressure > 0)
    refuse("coarsens no quiet material (resolution.coarsen_burnt, resolution.quiet_pressure_GPa): "
           "it is merged by the cells of its initial positions, and a cell's particles may lie "
           "on two ranks");
}

// The decomposition's figures over the ranks, for the summary.
template <int D>
io::Json parallel_figures(const Simulation<D>& sim) {
  const auto& c = sim.comm();
  io::Json j(io::Json::Object{});
  j.set("ranks", c.size());
  const auto* d = sim.decomposition();
  if (!d) return j;
  const auto& st = d->stats();
  const double steps = std::max(1.0, static_cast<double>(sim.steps()));
  const double n = static_cast<double>(sim.particles().n_real);
  j.set("migrations", st.migrations);
  j.set("repartitions", st.repartitions);
  j.set("halo_per_evaluation_mean", c.sum(st.fills > 0 ? st.halo_particles / st.fills : 0.0));
  j.set("bytes_sent_per_step", c.sum(st.bytes_sent) / steps);
  j.set("particles_migrated", c.sum(st.migrated));
  j.set("particles_per_rank_max", c.max(n));
  j.set("particles_per_rank_min", c.min(n));
  return j;
}

template <int D>
std::string particle_state(const sph::ParticleSet<D>& p, std::size_t a) {
  return fmt::format("particle {} (id {}, material {}): x = {} mm, v = {} mm/us, rho = {:.6g} "
                     "g/cm3, e = {:.6g} kJ/g, P = {:.6g} GPa, h = {:.4g} mm",
                     a, p.id[a], p.material[a], vector_text<D>(p.x[a]), vector_text<D>(p.v[a]),
                     p.rho[a], p.e[a], p.P[a], p.h[a]);
}

// Per gauge: when the shock arrived (first P >= 1 GPa) and the peak pressure.
std::string gauge_report(const diagnostics::Gauges& g, const std::vector<double>& depths) {
  std::string out;
  for (std::size_t k = 0; k < depths.size(); ++k) {
    const auto& P = g.pressures()[k];
    const double arrival = diagnostics::arrival_time(g.times(), P, 1.0);
    double peak = 0.0;  // NaN samples (outside an open domain) left out
    for (double x : P)
      if (x > peak) peak = x;
    out += arrival < 0 ? fmt::format("  gauge {:>6g} mm: no shock (P < 1 GPa), peak {:.3f} GPa\n",
                                     depths[k], peak)
                       : fmt::format("  gauge {:>6g} mm: shock at {:.4f} us, peak {:.3f} GPa\n",
                                     depths[k], arrival, peak);
  }
  return out;
}

// The shock front's trajectory on the axis (detonation_front.hpp): one row per advance.
std::string front_csv(const DetonationFront& f) {
  std::string out = "t_us,depth_mm,P_GPa\n";
  for (const auto& q : f.trajectory()) out += fmt::format("{},{},{}\n", q.t, q.X, q.P);
  return out;
}

std::string reaction_report(const std::optional<Reaction>& r) {
  if (!r) return "";
  const std::string det = r->detonated()
                              ? fmt::format("detonated: L_run = {:.4f} mm at t = {:.4f} us",
                                            r->L_run(), r->t_det())
                              : "no detonation";
  const auto& fb = r->first_burnt();
  const std::string other =
      r->rule() == DetonationRule::front
          ? (fb.detonated ? fmt::format("first F = 1 at {:.4f} mm", fb.L_run) : "no particle at F = 1")
          : (r->front().detonated() ? fmt::format("front at detonation speed from {:.4f} mm", r->front().L_run())
                                    : "front never at detonation speed");
  return fmt::format("  reaction: max F = {:.4f}, {} ({} rule; {}), f_d = {:.4f}; front at {:.4f} mm, "
                     "{:.3f} mm/us (D_CJ {:.3f}); sub-steps max {}, mean {:.2f}\n",
                     r->max_F(), det, r->rule() == DetonationRule::front ? "front" : "first_burnt",
                     other, r->f_d(), std::max(r->front().front(), 0.0), r->front().speed(),
                     r->cj().D, r->substeps().max, r->substeps().mean());
}

io::ReactionFigures reaction_figures(const Reaction& r, const ReactionConfig& cfg) {
  io::ReactionFigures f;
  f.max_F = r.max_F();
  f.detonated = r.detonated();
  f.L_run_mm = r.L_run();
  f.t_det_us = r.t_det();
  f.f_d = r.f_d();
  f.rule = r.rule() == DetonationRule::front ? "front" : "first_burnt";
  f.front = {r.front().detonated(), r.front().L_run(), r.front().t_det()};
  f.first_burnt = {r.first_burnt().detonated, r.first_burnt().L_run, r.first_burnt().t_det};
  f.front_depth_mm = std::max(r.front().front(), 0.0);
  f.front_speed = r.front().speed();
  f.D_CJ = r.cj().D;
  f.P_CJ = r.cj().P;
  f.e0 = r.rest_energy();
  f.F0max = r.F0max();
  f.substeps_limit = cfg.substeps_max;
  f.substeps_max = r.substeps().max;
  f.substeps_mean = r.substeps().mean();
  f.substeps_mean_of_step_max = r.substeps().mean_step_max();
  return f;
}

double relative(double now, double then, double scale) {
  return scale > 0 ? std::abs(now - then) / scale : 0.0;
}

template <int D>
std::string scene_line(const Scene<D>& s) {
  std::string line;
  for (const auto& [name, n] : s.bodies) line += fmt::format("{}{} {} particles", line.empty() ? "" : ", ", name, n);
  return line;
}

// Everything a checkpoint holds beside the simulation: the observers' histories, the
// totals at t = 0 and the wall time spent before (a continued run adds its own).
template <int D>
struct RunState {
  Simulation<D>& sim;
  GaugeObserver<D>& gauges;
  PairingObserver<D>& pairing;
  SnapshotObserver<D>* snapshots;
  Totals& start;
  double& wall_before;
  std::function<double()> wall;

  void archive(io::Archive& a) {
    a & sim & gauges & pairing;
    bool snaps = snapshots != nullptr;
    a & snaps;
    if (snaps != (snapshots != nullptr)) throw std::runtime_error("checkpoint: the snapshots differ");
    if (snapshots) a & *snapshots;
    a & start.mass & start.momentum & start.energy & start.kinetic;
    double spent = a.is_loading() ? 0.0 : wall_before + wall();
    a & spent;
    if (a.is_loading()) wall_before = spent;
  }
};

// Writes the checkpoint every `interval_s` of wall time (0: only when asked).
template <int D>
struct CheckpointObserver : Observer<D> {
  RunState<D>& state;
  std::string path, deck_echo;
  double interval_s, last_s = 0;
  CheckpointObserver(RunState<D>& st, std::string file, std::string echo, double interval)
      : state(st), path(std::move(file)), deck_echo(std::move(echo)), interval_s(interval) {}

  // In a distributed run the first rank's clock decides, every rank writes its particles
  // into one file (MPI-IO), and the first writes the rest (its failure is every rank's).
  void stepped(const Simulation<D>& s) override {
    const bool due = interval_s > 0 && state.wall() - last_s >= interval_s;
    if (s.comm().distributed() ? s.comm().any(s.comm().root() && due) : due) save();
  }
  void save() {
    const auto& comm = state.sim.comm();
    const std::string dir = std::filesystem::path(path).parent_path().string();
    const std::vector<std::string> before = state.sim.checkpoint_particles();
    state.sim.write_checkpoint_particles(dir);
    on_first_rank(comm, [&] {
      write_checkpoint(path, D, deck_echo, [this](io::Archive& a) { state.archive(a); });
      // The checkpoint names its particles' files now: those before go.
      const std::vector<std::string> now = state.sim.checkpoint_particles();
      for (const auto& file : before)
        if (std::find(now.begin(), now.end(), file) == now.end()) std::remove((dir + "/" + file).c_str());
    });
    last_s = state.wall();
  }
  // A finished run keeps no checkpoint.
  void discard(const io::RunDirectory& dir) const {
    dir.remove(kCheckpointFile);
    for (const auto& file : state.sim.checkpoint_particles()) dir.remove(file);
  }
};

const char* signal_name(int s) { return s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : "a signal"; }


// The open boundaries of the deck's domain.inflow and domain.outflow (section 6.2), or null.
template <int D>
MovingDomain<D>* add_open_domain(Simulation<D>& sim, const RunConfig& cfg,
                                 std::function<void(const std::string&)> log) {
  if (!cfg.domain.active()) return nullptr;
  const auto& s = cfg.scene;
  DomainGeometry g;
  g.pellet = kPelletMaterial;
  g.materials = sim.materials().size();
  g.face = {s.pellet_length, 0.5 * s.pellet_width, 0.5 * s.pellet_width};
  g.start = {0.0, 0.5 * s.width, 0.5 * s.width};
  g.axes.push_back(0);
  if (!s.periodic)
    for (int k = 1; k < D; ++k) g.axes.push_back(k);
  auto stage = std::make_unique<MovingDomain<D>>(cfg.domain, g, std::move(log));
  auto* raw = stage.get();
  sim.add_stage(std::move(stage));
  return raw;
}

template <int D>
RunOutcome run_scene(const deck::Deck& deck, const RunConfig& cfg, const std::string& out_dir,
                     std::FILE* out, const RunOptions& opt, const parallel::Comm& comm) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::function<double()> wall = [wall0] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  const SceneShare share{comm.rank(), comm.size()};  // no rank builds the whole scene
  Simulation<D> sim(make_scene<D>(cfg, share), cfg.sph, step_settings(cfg), cfg.reaction, comm,
                    cfg.parallel);
  const auto& p = sim.particles();

  std::optional<io::RunDirectory> directory;
  on_first_rank(comm, [&] {
    directory.emplace(out_dir, opt.restart ? io::DirectoryUse::resume
                               : opt.overwrite ? io::DirectoryUse::overwrite
                                               : io::DirectoryUse::fresh);
  });
  if (!directory) directory.emplace(io::RunDirectory::inert(out_dir));
  io::RunDirectory& dir = *directory;
  GaugeObserver<D> gauges(diagnostics::Gauges(cfg.gauge_depths, cfg.gauge_interval,
                                              cfg.gauges_follow_material, sim.scene().gauge_material));
  using Table = diagnostics::Gauges::Table;
  std::vector<std::pair<Table, std::string>> gauge_files = {
      {Table::pressure, dir.file("gauges.csv")}, {Table::pressure_max, dir.file("gauges_max.csv")}};
  if (sim.reaction()) gauge_files.emplace_back(Table::burn_fraction, dir.file("gauges_F.csv"));
  if (dir.writes()) gauges.stream_to(gauge_files, cfg.snapshot_interval, !opt.restart);
  PairingObserver<D> pairing;
  std::optional<SnapshotObserver<D>> snaps;
  if (cfg.snapshots) snaps.emplace(dir.file("snapshots"), cfg.snapshot_interval, cfg.t_end, comm.get());

  if (auto* adaptive = add_resolution_stage(sim, cfg, [&dir](const std::string& l) { dir.log(l); }); adaptive && snaps)
    snaps->add_grid(dir.file("grid"), [adaptive](double t) { return adaptive->grid_snapshot(t); }, comm.root());

  MovingDomain<D>* domain = add_open_domain(sim, cfg, [&dir](const std::string& l) { dir.log(l); });

  Totals start;
  double wall_before = 0;
  RunState<D> state{sim, gauges, pairing, snaps ? &*snaps : nullptr, start, wall_before, wall};
  const std::string echo = io::deck_echo(deck).dump();
  CheckpointObserver<D> checkpoint(state, dir.file(kCheckpointFile), echo, cfg.checkpoint_interval_s);
  if (opt.restart) {
    sim.set_checkpoint_directory(out_dir);
    read_checkpoint(dir.file(kCheckpointFile), D, echo, [&state](io::Archive& a) { state.archive(a); });
    dir.remove("summary.json");  // the stopped run's, until this one writes its own
    dir.log(fmt::format("ignis run {} --restart {}: continued from the checkpoint at t = {:.6g} us, "
                        "step {}", deck.source(), out_dir, sim.time(), sim.steps()));
  } else {
    start = totals(p, comm);
    dir.log(fmt::format("ignis run {}  ->  {}", deck.source(), out_dir));
    dir.log(fmt::format("{}, dx = {:.4g} um, h = {:.4g} um", scene_line(sim.scene()),
                        cfg.scene.dx * 1e3, cfg.scene.dx * cfg.scene.h_over_dx * 1e3));
    for (const auto& fact : sim.scene().facts) dir.log(fact);
    if (comm.distributed())
      dir.log(fmt::format("distributed over {} ranks ({} particles on the first)", comm.size(), p.n_real));
    if (sim.reaction())
      dir.log(fmt::format("reaction: Ignition & Growth, F0max = {:g}, N_sub,max = {}{}",
                          sim.reaction()->F0max(), cfg.reaction.substeps_max,
                          cfg.reaction.smoothing ? ", burn-ratio smoothing" : ""));
  }
  sim.add_observer(&gauges);
  if (D > 1) sim.add_observer(&pairing);
  if (snaps) sim.add_observer(&*snaps);
  std::optional<ProgressObserver<D>> progress;
  if (out) {
    progress.emplace(Progress(cfg.t_end, cfg.progress_interval_s, out,
                              [&dir](const std::string& l) { dir.log(l); }),
                     wall, [&dir](const std::string& l) { dir.log(l); });
    sim.add_observer(&*progress);
  }
  sim.add_observer(&checkpoint);  // last: it saves what the others made of the step

  RunOutcome outcome;
  auto fail = [&outcome](std::string why) {
    if (outcome.exit_code != 0) return;  // the first failure is the run's
    outcome.exit_code = 2;
    outcome.exit = std::move(why);
  };
  try {
    sim.run_until(cfg.t_end, [&](const Simulation<D>& s) {
      // Every rank stops at the same step, whichever got the signal first.
      if (comm.any(stop_signal() != 0)) return true;
      if (!(cfg.reaction.stop_at_detonation && s.reaction() && s.reaction()->detonated())) return false;
      dir.log(fmt::format("detonation at t = {:.6g} us: stopped (reaction.stop_at_detonation)", s.time()));
      return true;
    });
  } catch (const UnphysicalState& e) {
    // Released material below its rest energy is where the equal split of the pair work
    // takes it (docs/physics.md, "Who gets a pair's work").
    const bool hint = !cfg.sph.own_work && std::string(e.what()).find("c^2 < 0") != std::string::npos;
    fail(fmt::format("{} at step {}, t = {:.6g} us: {}{}", e.what(), sim.steps(), sim.time(),
                     particle_state(p, e.particle),
                     hint ? " (if this is material released at a free face, sph.work_split = "
                            "\"own\" gives each particle its own expansion work)"
                          : ""));
  } catch (const io::OutputError& e) {
    fail(fmt::format("output failed at step {}: {}", sim.steps(), e.what()));
  } catch (const std::bad_alloc&) {
    fail(fmt::format("out of memory at step {}, t = {:.6g} us (ignis info estimates a deck's "
                     "memory)", sim.steps(), sim.time()));
  } catch (const std::exception& e) {
    // Any other failure inside the loop (a regularisation's transfer that finds no site for
    // a material throws std::invalid_argument) still ends in summary.json and the last
    // snapshot of the state before it.
    fail(fmt::format("{} (step {})", e.what(), sim.steps()));
  }
  // The signal one rank got is every rank's (a launcher may deliver it to some only).
  const int signal = static_cast<int>(comm.max(static_cast<long>(stop_signal())));
  if (outcome.exit_code == 0 && signal != 0 && sim.time() < cfg.t_end * (1 - 1e-12)) {
    fail("interrupted");
    dir.log_quietly(fmt::format("interrupted by {} at step {}, t = {:.6g} us: the last snapshot, a "
                                "checkpoint (ignis run DECK --restart {}) and summary.json follow",
                                signal_name(signal), sim.steps(), sim.time(), out_dir));
    try {
      checkpoint.save();  // before the last snapshot, which is not on the series' schedule
    } catch (const std::exception& e) {
      dir.log_quietly(std::string("cannot write the checkpoint: ") + e.what());
    }
  }
  outcome.steps = sim.steps();
  try {
    sim.finish();
  } catch (const std::exception& e) {
    fail(fmt::format("output failed at the end: {}", e.what()));
  }
  outcome.wall_s = wall_before + wall();
  if (outcome.exit_code != 0) dir.log_quietly("FAILED: " + outcome.exit);

  const Totals end = totals(p, comm);
  io::RunFigures f;
  f.wall_s = outcome.wall_s;
  f.steps = outcome.steps;
  f.t_end_us = sim.time();
  f.particles = sim.particles_total();
  f.particles_initial = sim.particles_initial();
  f.particles_max = std::max(sim.particles_max(), f.particles);
  f.particles_mean = sim.particles_mean();
  f.particle_steps = sim.particle_steps();
  f.dimension = D;
  f.threads = cfg.threads;
  {  // over the particles that have a list, as on one rank
    const auto& nl = sim.work().neighbours;
    std::vector<double> listed = {static_cast<double>(nl.entries()), static_cast<double>(nl.particles() - nl.skipped)};
    comm.sum(listed);
    f.neighbours_mean = listed[1] > 0 ? listed[0] / listed[1] : 0.0;
  }
  f.rest_skipped = comm.sum(sim.work().rest.skipped_total) / std::max(1.0, comm.sum(sim.work().rest.evaluated));
  if (comm.distributed()) f.parallel = parallel_figures(sim);
  f.drift_mass = relative(end.mass, start.mass, start.mass);
  f.drift_momentum = relative(end.momentum, start.momentum, std::abs(start.momentum));
  f.drift_energy = relative(end.energy, start.energy, start.kinetic);
  if (domain && domain->ready) {  // the ledger's closure: what left and entered is not drift
    const auto c = domain->closure(sim);
    f.drift_mass = relative(c.mass, 0.0, start.mass);
    f.drift_momentum = relative(c.momentum, 0.0, std::abs(start.momentum));
    f.drift_energy = relative(c.energy, 0.0, start.kinetic);
    f.domain = domain->ledger(sim, std::abs(start.momentum), start.kinetic);
  }
  f.pairing = pairing.all;
  f.pairing_intact = pairing.intact;
  // Skipped particles (at rest) have no closest neighbour: infinity, never the minimum
  // unless every particle was skipped.
  const auto& closest = sim.work().rates.closest;
  const double dx0 = sim.scene().spacing;
  const bool some = !closest.empty() && sim.work().neighbours.skipped < p.n_real;
  if (comm.any(some)) {
    const double nearest = some ? *std::min_element(closest.begin(), closest.end()) : std::numeric_limits<double>::infinity();
    f.end_closest_over_dx = comm.min(nearest) / dx0;
    f.end_close_particles = comm.sum(static_cast<long>(std::count_if(
        closest.begin(), closest.end(), [dx0](double d) { return d < 0.2 * dx0; })));
  }
  std::optional<io::ReactionFigures> rx;
  if (sim.reaction()) rx = reaction_figures(*sim.reaction(), cfg.reaction);
  f.reaction = rx ? &*rx : nullptr;
  outcome.report = gauge_report(gauges.gauges, cfg.gauge_depths) + reaction_report(sim.reaction()) +
                   fmt::format("  drift: momentum {:.2e}, energy {:.2e} (of the impact's)\n",
                               f.drift_momentum, f.drift_energy);
  try {
    if (sim.reaction()) dir.write("front.csv", front_csv(sim.reaction()->front()));
    if (domain) dir.write("domain.csv", domain->csv());
  } catch (const io::OutputError& e) {
    fail(fmt::format("output failed at the end: {}", e.what()));
  }
  // Last, and "ok" only when every other file is in place.
  f.exit = outcome.exit;
  try {
    dir.write("summary.json", io::summary_json(deck, f).dump());
  } catch (const io::OutputError& e) {
    fail(fmt::format("output failed at the end: {}", e.what()));
    outcome.exit = fmt::format("{}; no summary.json: {}", outcome.exit, e.what());
  }
  if (outcome.exit_code == 0) checkpoint.discard(dir);  // the run is complete
  dir.log_quietly(fmt::format("done: {} steps, {:.2f} s wall, exit {}\n{}", outcome.steps,
                              outcome.wall_s, outcome.exit, outcome.report));
  return outcome;
}

std::string wall_text(double s) {
  if (s >= 3600) return fmt::format("{:.1f} h", s / 3600);
  if (s >= 60) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.2g} s", s);
}

}  // namespace

RunOutcome run_simulation(const deck::Deck& deck, const std::string& out_dir, std::FILE* out,
                          const RunOptions& opt) {
  const parallel::Comm comm = parallel::launched_world();
  const RunConfig cfg = make_config(deck);
  omp_set_num_threads(cfg.threads);
  if (comm.distributed()) check_distributable(cfg);
  // The estimate is the whole run's, against one machine's memory: a distributed run's
  // ranks share it only when they share the machine, so it is checked there alone.
  if (!opt.force && !opt.restart && !comm.distributed()) check_resources(estimate_run(cfg), cfg, out_dir);
  if (!comm.root()) out = nullptr;  // one progress line
  switch (cfg.scene.dimension) {
    case 1: return run_scene<1>(deck, cfg, out_dir, out, opt, comm);
    case 2: return run_scene<2>(deck, cfg, out_dir, out, opt, comm);
    default: return run_scene<3>(deck, cfg, out_dir, out, opt, comm);
  }
}

std::string describe_run(const deck::Deck& deck) {
  const RunConfig cfg = make_config(deck);
  omp_set_num_threads(cfg.threads);
  const RunEstimate e = estimate_run(cfg);
  const double available = available_memory_bytes();
  return fmt::format(
      "deck            {}\n"
      "scene           {} ({}D)\n"
      "particles       {:.6g}, {:.1f} neighbours each, {:.2f} ghosts per particle{}\n"
      "spacing         {:.4g} um, h = {:.4g} um\n"
      "first step      {:.4e} us\n"
      "steps           at most ~{:.3g} to t = {:g} us\n"
      "particle-steps  {:.3e}\n"
      "memory (est.)   {}{}\n"
      "output (est.)   {} ({:.0f} snapshots of {})\n"
      "wall (est.)     ~{} on {} thread{} (an order of magnitude: bench/RESULTS.md's rates)\n",
      deck.source(), deck.string("scene.kind"), cfg.scene.dimension, e.particles, e.neighbours,
      e.ghosts_per_particle,
      e.coarsening > 1 ? fmt::format(" (from a copy at {:.3g}x the spacing)", e.coarsening) : "",
      cfg.scene.dx * 1e3, cfg.scene.dx * cfg.scene.h_over_dx * 1e3, e.first_dt, e.steps, cfg.t_end,
      e.particle_steps, bytes_text(e.memory_bytes),
      available > 0 ? fmt::format(" of {} available", bytes_text(available)) : "",
      bytes_text(e.output_bytes), e.snapshots, bytes_text(e.snapshot_bytes), wall_text(e.wall_s),
      cfg.threads, cfg.threads > 1 ? "s" : "");
}

}  // namespace ignis
