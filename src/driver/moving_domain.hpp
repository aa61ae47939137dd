// Section 6.2's moving domain: open boundaries that follow the shock through the pellet.
//
// Inflow: the pellet beyond the inflow boundaries (its far face x = L and, in 2D/3D, its
// lateral faces |y|, |z| = W_p/2) is a reserve of particles in its rest state, outside the
// simulation. A buffer at least the kernel's reach (2 h) deep beyond each boundary holds its
// particles in that state (ParticleSet::held: evaluated, not integrated), so that no
// particle inside sees the missing material: the boundary sends no wave in, also where the
// pellet at rest is not at P = 0 (PHYSICS-NOTES). The reserve is released into the buffer a
// chunk at a time, inside a step before its evaluation (Stage::insert_held): no evaluation
// of its own, so the run inside is the closed domain's but for what the boundary holds.
// The boundary stops at the pellet's real face.
//
// The boundary's speed is prescribed (the report's) or tracked: it stays `lead` ahead of the
// shock front, the foremost pellet particle whose compression -h div v / c exceeds a
// threshold, found each step.
//
// Outflow: material behind a plane across the flight axis (a distance behind the inflow
// boundary, the report's, or behind the front) is held in its thermodynamic state, and so
// holds its pressure against the material ahead (a cut there would send a rarefaction
// toward the front). It moves with the flow: before each step every buffer particle takes
// the kernel-weighted mean velocity of its neighbours ahead of it (nearest the domain
// first, so the flow's velocity carries through the buffer). A buffer frozen in its own
// velocity is a piston: the products of a detonation expand back toward the impact face,
// piled up against it and failed (c^2 < 0, 2D 6.2 at 0.395 us); one integrated under the
// forces yields but thins, and its pressure falls (1.3 against 2.2 GPa near the cut). The
// momentum and energy those velocities change are booked. It is removed once a buffer deep.
//
// The ledger: what entered (the reserve at its rest state), what left, and what the held
// particles' rates would have given them and the integrator withheld (StepWorkspace::
// held_back: the inflow buffer's momentum and kinetic energy, every buffer's heating).
// Inside = initial + added - removed - held back, to round-off.
//
// Over several ranks each rank keeps the reserve it owned at the start and its share of the
// buffers; what enters goes to the ranks that own its place (Simulation::route), the ledger's
// budgets are summed over the ranks as they change, and the buffer's velocities are set in
// rounds: a particle takes its velocity once every buffer particle ahead of it within its
// kernel has its own, the halo's refreshed between rounds (the serial sweep's result).
#pragma once
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "particles/ghosts.hpp"
#include "particles/kernel.hpp"
#include "src/deck/config.hpp"
#include "src/driver/observers.hpp"
#include "src/driver/simulation.hpp"
#include "src/io/json.hpp"

namespace ignis {

// Mass, momentum along the flight axis, total energy and reacted mass m F of some particles,
// with the mass of each material.
struct Budget {
  double mass = 0, momentum = 0, energy = 0, reacted = 0;
  std::vector<double> material_mass;
  Budget& operator+=(const Budget& b) {
    mass += b.mass;
    momentum += b.momentum;
    energy += b.energy;
    reacted += b.reacted;
    if (material_mass.size() < b.material_mass.size()) material_mass.resize(b.material_mass.size(), 0.0);
    for (std::size_t k = 0; k < b.material_mass.size(); ++k) material_mass[k] += b.material_mass[k];
    return *this;
  }
  template <class A>
  void archive(A& a) { a & mass & momentum & energy & reacted & material_mass; }
};

// A budget of each rank's particles summed over the ranks (itself on one process).
inline Budget over_ranks(Budget b, const parallel::Comm& comm) {
  if (!comm.distributed()) return b;
  std::vector<double> v = {b.mass, b.momentum, b.energy, b.reacted};
  v.insert(v.end(), b.material_mass.begin(), b.material_mass.end());
  comm.sum(v);
  b.mass = v[0], b.momentum = v[1], b.energy = v[2], b.reacted = v[3];
  std::copy(v.begin() + 4, v.end(), b.material_mass.begin());
  return b;
}

// The budget of p's real particles for which `which(a)` holds.
template <int D, class Which>
Budget budget_of(const sph::ParticleSet<D>& p, std::size_t materials, Which&& which) {
  Budget b;
  b.material_mass.assign(materials, 0.0);
  for (std::size_t a = 0; a < p.n_real; ++a) {
    if (!which(a)) continue;
    b.mass += p.m[a];
    b.momentum += p.m[a] * p.v[a][0];
    b.energy += p.m[a] * (p.e[a] + 0.5 * p.v[a].squaredNorm());
    if (!p.F.empty()) b.reacted += p.m[a] * p.F[a];
    b.material_mass[static_cast<std::size_t>(p.material[a])] += p.m[a];
  }
  return b;
}

// The distance of x from the flyer's axis along `axis` (its depth along the flight axis 0).
template <int D>
double reach_along(const sph::Vec<D>& x, int axis) {
  return axis == 0 ? x[0] : std::abs(x[axis]);
}

// The shock front along `axis`: the foremost real particle of `material`, not held, whose
// compression -h div v / c (rates of the last evaluation) exceeds `threshold`; -infinity
// where none does.
template <int D>
double foremost_compression(const sph::ParticleSet<D>& p, const sph::Rates<D>& r, int material,
                            int axis, double threshold) {
  double front = -std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < p.n_real && a < r.dlnrho.size(); ++a) {
    if (p.material[a] != material || p.is_held(a)) continue;
    if (p.h[a] * r.dlnrho[a] > threshold * p.c[a]) front = std::max(front, reach_along<D>(p.x[a], axis));
  }
  return front;
}

// Where the open boundaries stand at one time (a row of domain.csv).
struct DomainSample {
  double t = 0;
  std::array<double, 3> front{}, inflow{};
  double speed = 0, outflow = 0;
  double particles = 0;
  double closure_momentum = 0, closure_energy = 0;  // the ledger's, absolute
  template <class A>
  void archive(A& a) {
    for (auto& x : front) a & x;
    for (auto& x : inflow) a & x;
    a & t & speed & outflow & particles & closure_momentum & closure_energy;
  }
};

// The set-up of the open boundaries that the scene fixes.
struct DomainGeometry {
  int pellet = 1;               // the pellet's material
  std::size_t materials = 2;
  std::array<double, 3> face{};  // the pellet's real faces: x = L, |y|, |z| = W_p / 2
  std::array<double, 3> start{}; // the front before the impact: x = 0, the flyer's edge
  std::vector<int> axes;         // the axes with an inflow boundary
};

template <int D>
struct MovingDomain : Stage<D> {
  static constexpr double inf = std::numeric_limits<double>::infinity();
  using Inflow = RunConfig::OpenDomain::Inflow;
  using Outflow = RunConfig::OpenDomain::Outflow;
  enum Hold : std::uint8_t { free = 0, inflow_buffer = 1, outflow_buffer = sph::kOutflowHeld };

  RunConfig::OpenDomain cfg;
  DomainGeometry geo;
  std::function<void(const std::string&)> log;
  double lead = 0, buffer = 0, chunk = 0, spacing = 0;
  double sample_interval = 1e-3;  // us between rows of domain.csv
  double speed_window = 0.02;     // us over which the front's speed is fitted

  sph::ParticleSet<D> reserve;     // the pellet not yet inside, at its rest state
  std::array<double, 3> boundary{};  // the inflow boundaries (infinity: stopped at the face)
  std::array<double, 3> released{};  // the reserve is inside up to here
  std::array<double, 3> front{};
  double outflow = -inf, cut = -inf;  // the outflow boundary; removed below `cut`
  Budget inside_at_start, added, removed;
  Budget supplied;  // what setting the outflow buffer's velocities gave it
  std::vector<DomainSample> samples;
  double next_sample = 0;
  long releases = 0, cuts = 0;
  bool stopped_unreleased = false;  // a boundary stopped at a face since the last release
  bool ready = false;               // at_start is done: the ledger has its start
  bool release_pending = false;     // a chunk of the reserve enters in the next step

  MovingDomain(const RunConfig::OpenDomain& c, DomainGeometry g, std::function<void(const std::string&)> l)
      : cfg(c), geo(std::move(g)), log(std::move(l)) {
    boundary.fill(inf);
    released.fill(inf);
    front.fill(-inf);
  }

  bool inflow() const { return cfg.inflow != Inflow::off; }
  sph::ParticleSet<D>* kept_apart() override { return &reserve; }

  void at_start(Simulation<D>& sim) override {
    auto& p = sim.particles();
    const auto& comm = sim.comm();
    p.drop_ghosts();
    p.held.assign(p.n_real, free);
    // The pellet's coarsest particles (after any zoning) set the buffer and the lead.
    double h = 0, h_fine = std::numeric_limits<double>::infinity(), spacing_fine = h_fine;
    for (std::size_t a = 0; a < p.n_real; ++a) {
      if (p.material[a] != geo.pellet) continue;
      const double s = std::pow(p.m[a] / p.rho[a], 1.0 / D);
      h = std::max(h, p.h[a]);
      spacing = std::max(spacing, s);
      h_fine = std::min(h_fine, p.h[a]);
      spacing_fine = std::min(spacing_fine, s);
    }
    h = comm.max(h), spacing = comm.max(spacing), h_fine = comm.min(h_fine), spacing_fine = comm.min(spacing_fine);
    buffer = 2.0 * h + spacing;
    lead = cfg.lead > 0 ? cfg.lead : 6.0 * h;
    if (inflow() && lead < buffer)
      throw std::runtime_error(fmt::format(
          "key 'domain.lead_um': expected at least the buffer's depth, 2 h + one spacing = {:.4g} um (the "
          "front's kernel would reach the held particles), got {:g}", buffer * 1e3, lead * 1e3));
    // The outflow plane at least two buffers of the finest particles (the shocked ones, in
    // mode ahead) behind the front: the SPH shock is 3-4 h wide.
    const double closest = 2.0 * (2.0 * h_fine + spacing_fine) + (cfg.outflow == Outflow::behind_inflow ? lead : 0.0);
    if (cfg.outflow != Outflow::off && cfg.outflow_distance < closest)
      throw std::runtime_error(fmt::format(
          "key 'domain.outflow_distance_um': expected at least {:.4g} um (two buffers of 2 h + one spacing of the finest particles behind "
          "the front{}), got {:g}", closest * 1e3, cfg.outflow == Outflow::behind_inflow ? ", and the lead" : "",
          cfg.outflow_distance * 1e3));
    chunk = std::max(2.0 * lead, 20.0 * spacing);  // a deeper buffer costs little: at rest, it is skipped
    for (int k = 0; k < D; ++k) front[k] = geo.start[k];
    if (inflow()) {
      for (int k : geo.axes) boundary[k] = front[k] + lead;
      stop_at_faces();
      for (int k : geo.axes) released[k] = boundary[k] < inf ? boundary[k] + buffer + chunk : inf;
      std::vector<std::uint32_t> in, out;
      for (std::uint32_t a = 0; a < p.n_real; ++a) (beyond_released(p.x[a]) && p.material[a] == geo.pellet ? out : in).push_back(a);
      reserve = sph::subset(p, out);
      p = sph::subset(p, in);
      label_inflow(p, 0);
      stopped_unreleased = false;
    }
    move_outflow();
    hold_outflow(p);
    inside_at_start = over_ranks(budget_of(p, geo.materials, [](std::size_t) { return true; }), comm);
    added.material_mass.assign(geo.materials, 0.0);
    removed.material_mass.assign(geo.materials, 0.0);
    log(fmt::format("open domain: {} particles inside, {} in the reserve; inflow {} (lead {:.4g} um, buffer {:.4g} um), "
                    "outflow {}", comm.sum(std::uint64_t{p.n_real}), comm.sum(std::uint64_t{reserve.n_real}), inflow_text(), lead * 1e3, buffer * 1e3, outflow_text()));
    sample(sim);
    ready = true;
  }

  void before_step(Simulation<D>& sim) override {
    auto& p = sim.particles();
    const auto& r = sim.work().rates;
    // The front never passes the pellet's faces: material compressed beyond them (products
    // breaking out of the far face) is no longer the shock in the pellet.
    std::vector<double> foremost(D);
    for (int k = 0; k < D; ++k) foremost[k] = foremost_compression<D>(p, r, geo.pellet, k, cfg.front_threshold);
    sim.comm().max(foremost);
    for (int k = 0; k < D; ++k) front[k] = std::min(geo.face[k], std::max(front[k], foremost[k]));
    if (inflow()) {
      for (int k : geo.axes) {
        if (boundary[k] == inf) continue;
        const double to = cfg.inflow == Inflow::tracked ? front[k] + lead : geo.start[k] + lead + cfg.speed * sim.time();
        boundary[k] = std::max(boundary[k], to);
      }
      stop_at_faces();
      stop_if_overrun(sim);
      label_inflow(p, p.n_real);
    }
    move_outflow();
    hold_outflow(p);
    follow_flow(sim);
    bool changed = false;
    // A chunk of the reserve enters inside the next step (insert_held), in its evaluation;
    // what a boundary stopping at a face lets in enters now, re-evaluated.
    if (inflow() && stopped_unreleased) changed |= release(sim, p, false);
    else if (inflow() && release_due()) release_pending = true;
    if (outflow - buffer - chunk > cut) changed |= remove_behind(sim, p);
    if (changed) sim.reevaluate();
    if (sim.time() >= next_sample) sample(sim);
  }

  bool insert_held(Simulation<D>& sim, sph::ParticleSet<D>& p) override {
    if (!release_pending) return false;
    release_pending = false;
    return release(sim, p, true);
  }

  // The reserve is not here: a checkpoint keeps it as the particles kept apart.
  void archive(io::Archive& a) override {
    a & lead & buffer & chunk & spacing;
    for (auto* arr : {&boundary, &released, &front})
      for (auto& x : *arr) a & x;
    a & outflow & cut & inside_at_start & added & removed & supplied & samples & next_sample & releases & cuts & stopped_unreleased & ready & release_pending;
  }

  // The rows of domain.csv.
  std::string csv() const {
    std::string out = "t_us,front_x_mm,front_speed_mm_us";
    for (int k = 1; k < D; ++k) out += fmt::format(",front_{}_mm", "yz"[k - 1]);
    out += ",inflow_x_mm";
    for (int k = 1; k < D; ++k) out += fmt::format(",inflow_{}_mm", "yz"[k - 1]);
    out += ",outflow_x_mm,particles,closure_momentum,closure_energy\n";
    for (const auto& s : samples) {
      out += fmt::format("{},{},{}", s.t, s.front[0], s.speed);
      for (int k = 1; k < D; ++k) out += fmt::format(",{}", s.front[k]);
      for (int k = 0; k < D; ++k) out += fmt::format(",{}", s.inflow[k]);
      out += fmt::format(",{},{},{},{}\n", s.outflow, s.particles, s.closure_momentum, s.closure_energy);
    }
    return out;
  }

  // The ledger of summary.json: what entered, left, crossed through the buffers and is
  // inside, and how well inside = at start + added - removed - held back closes (relative to
  // the mass, the flight-axis momentum and the kinetic energy brought in).
  // Collective.
  io::Json ledger(const Simulation<D>& sim, double momentum_scale, double energy_scale) const {
    const auto& p = sim.particles();
    const Budget inside = over_ranks(budget_of(p, geo.materials, [](std::size_t) { return true; }), sim.comm());
    const sph::HeldBack<D> back = sim.held_back_over_ranks();
    auto budget_json = [](const Budget& b) {
      io::Json j(io::Json::Object{});
      j.set("mass", b.mass);
      j.set("momentum", b.momentum);
      j.set("energy", b.energy);
      j.set("reacted_mass", b.reacted);
      j.set("material_mass", io::Json(b.material_mass));
      return j;
    };
    io::Json l(io::Json::Object{});
    l.set("inside_at_start", budget_json(inside_at_start));
    l.set("added", budget_json(added));
    l.set("removed", budget_json(removed));
    io::Json b(io::Json::Object{});
    b.set("momentum", back.momentum[0]);
    b.set("energy", back.energy);
    l.set("held_back", std::move(b));
    io::Json f(io::Json::Object{});
    f.set("momentum", supplied.momentum);
    f.set("energy", supplied.energy);
    l.set("outflow_velocities", std::move(f));
    l.set("inside", budget_json(inside));
    io::Json c(io::Json::Object{});
    const Closure cl = closure(sim);
    c.set("mass", cl.mass / std::max(inside_at_start.mass + added.mass, 1e-300));
    c.set("momentum", momentum_scale > 0 ? cl.momentum / momentum_scale : 0.0);
    c.set("energy", energy_scale > 0 ? cl.energy / energy_scale : 0.0);
    l.set("closure", std::move(c));
    l.set("reserve_particles", static_cast<double>(sim.comm().sum(std::uint64_t{reserve.n_real})));
    l.set("releases", static_cast<double>(releases));
    l.set("cuts", static_cast<double>(cuts));
    return l;
  }

  // Inside less (at start + added - removed - held back + what the outflow buffer's
  // velocities were given): zero to round-off. Collective.
  struct Closure {
    double mass = 0, momentum = 0, energy = 0;
  };
  Closure closure(const Simulation<D>& sim) const {
    const Budget inside = over_ranks(budget_of(sim.particles(), geo.materials, [](std::size_t) { return true; }), sim.comm());
    const sph::HeldBack<D> back = sim.held_back_over_ranks();
    return {inside.mass - (inside_at_start.mass + added.mass - removed.mass),
            inside.momentum - (inside_at_start.momentum + added.momentum - removed.momentum - back.momentum[0] + supplied.momentum),
            inside.energy - (inside_at_start.energy + added.energy - removed.energy - back.energy + supplied.energy)};
  }

 private:
  std::string inflow_text() const {
    if (!inflow()) return "off";
    return cfg.inflow == Inflow::tracked ? fmt::format("tracked (front threshold {:g})", cfg.front_threshold)
                                         : fmt::format("prescribed at {:g} km/s", cfg.speed);
  }
  std::string outflow_text() const {
    switch (cfg.outflow) {
      case Outflow::behind_inflow: return fmt::format("{:g} um behind the inflow boundary", cfg.outflow_distance * 1e3);
      case Outflow::behind_front: return fmt::format("{:g} um behind the front", cfg.outflow_distance * 1e3);
      default: return "off";
    }
  }

  // A boundary whose buffer reaches the pellet's face stops there: the rest enters.
  void stop_at_faces() {
    for (int k : geo.axes)
      if (boundary[k] < inf && boundary[k] + buffer >= geo.face[k]) {
        boundary[k] = released[k] = inf;
        stopped_unreleased = true;
      }
  }

  // The shock reaching the held inflow buffer (its particles would compress as the front's
  // do, -h div v / c above the default front threshold) would be reflected there: the run
  // stops, naming the keys that keep the boundary ahead. The SPH precursor at the boundary
  // is ~1e-7 at the default lead; a pellet at rest in tension (e = 0) releasing at its real
  // faces compresses less than 1e-2.
  // Collective: every rank stops, with the message of the first that saw it.
  void stop_if_overrun(const Simulation<D>& sim) const {
    const auto& p = sim.particles();
    const auto& r = sim.work().rates;
    std::string why;
    for (std::size_t a = 0; a < p.n_real && a < r.dlnrho.size() && why.empty(); ++a) {
      if (p.held[a] != inflow_buffer || !(p.h[a] * r.dlnrho[a] > 1e-2 * p.c[a])) continue;
      why = fmt::format(
          "the shock reached the held inflow buffer at t = {:.6g} us (x = {}; the front found at {:.4g} mm, the "
          "boundary at {:.4g} mm): the buffer would reflect it. Keep the boundary ahead: {}",
          sim.time(), vector_text<D>(p.x[a]), front[0], boundary[0],
          cfg.inflow == Inflow::prescribed ? "a larger domain.inflow_speed_km_s or domain.lead_um, or domain.inflow = \"tracked\""
                                           : "a lower domain.front_threshold or a larger domain.lead_um");
    }
    const auto& comm = sim.comm();
    if (!comm.any(!why.empty())) return;
    throw std::runtime_error(comm.broadcast(why, comm.min_location(why.empty() ? 1.0 : 0.0).second));
  }

  bool beyond_released(const sph::Vec<D>& x) const {
    for (int k : geo.axes)
      if (reach_along<D>(x, k) >= released[k]) return true;
    return false;
  }
  bool beyond_boundary(const sph::Vec<D>& x) const {
    for (int k : geo.axes)
      if (reach_along<D>(x, k) >= boundary[k]) return true;
    return false;
  }

  // Particles of the inflow buffer (from index `from` on, newly released ones, everything) are
  // held while beyond a boundary; a particle that was inside once stays free.
  void label_inflow(sph::ParticleSet<D>& p, std::size_t from) {
    for (std::size_t a = 0; a < p.n_real; ++a) {
      if (p.held[a] == outflow_buffer) continue;
      if (a >= from || p.held[a] == inflow_buffer) p.held[a] = beyond_boundary(p.x[a]) ? inflow_buffer : free;
    }
  }

  void move_outflow() {
    if (cfg.outflow == Outflow::behind_inflow && boundary[0] < inf) outflow = std::max(outflow, boundary[0] - cfg.outflow_distance);
    if (cfg.outflow == Outflow::behind_front) outflow = std::max(outflow, front[0] - cfg.outflow_distance);
  }

  void hold_outflow(sph::ParticleSet<D>& p) const {
    if (cfg.outflow == Outflow::off) return;
    for (std::size_t a = 0; a < p.n_real; ++a)
      if (p.x[a][0] < outflow) p.held[a] = outflow_buffer;
  }

  // Each outflow buffer particle takes the kernel-weighted mean velocity of its neighbours
  // ahead of it (the last evaluation's lists; not its own layer), nearest the domain first:
  // the buffer moves with the flow it holds back. What that changes is booked in
  // `supplied`. Over several ranks a particle waits for the buffer particles ahead of it in
  // the halo: rounds, with the halo's velocities refreshed between them, until every rank's
  // buffer is set (as many as the buffer's layers where a rank boundary runs along the
  // flight axis). Collective.
  void follow_flow(Simulation<D>& sim) {
    if (cfg.outflow == Outflow::off) return;
    auto& p = sim.particles();
    const auto& comm = sim.comm();
    const sph::NeighbourList& nl = sim.work().neighbours;
    std::vector<std::uint32_t> pending;
    for (std::uint32_t a = 0; a < p.n_real && a < nl.particles(); ++a)
      if (p.held[a] == outflow_buffer) pending.push_back(a);
    if (!comm.any(!pending.empty())) return;
    std::sort(pending.begin(), pending.end(), [&p](std::uint32_t a, std::uint32_t b) { return p.x[a][0] > p.x[b][0]; });
    // The halo as its ranks hold it now: their labels and their velocities after the step.
    sim.refresh_halo(p.held);
    sim.refresh_halo(p.v);
    const std::size_t sources = p.n_sources();  // real and halo particles, not images
    std::vector<std::uint8_t> set(sources, 1);  // 1: its velocity is final
    for (std::size_t b = p.n_real; b < sources; ++b) set[b] = p.held[b] != outflow_buffer;
    for (std::uint32_t a : pending) set[a] = 0;
    // Ahead by more than a round-off of h: a lattice's layer stays one layer (particles side
    // by side drift apart by 1e-16 of h, which would make one of them ahead of the other,
    // and which one depends on the order of sums: the ranks').
    auto ahead = [&](std::uint32_t a, auto&& f) {
      const double layer = p.x[a][0] + 1e-9 * p.h[a];
      for (std::uint32_t k = nl.offset[a]; k < nl.offset[a + 1]; ++k) {
        const std::uint32_t b = nl.index[k];
        if (b < sources && p.x[b][0] > layer) f(b);  // images and what is behind left out
      }
    };
    // This step's changes are summed apart and added once: a run adds ~1e7 of them, and
    // added one by one to the run's total their rounding grew the ledger's closure to 1e-9.
    double momentum = 0, energy = 0;
    for (;;) {
      std::vector<std::uint32_t> waiting;
      for (std::uint32_t a : pending) {
        bool ready = true;
        ahead(a, [&](std::uint32_t b) { ready = ready && set[b]; });
        if (!ready) {
          waiting.push_back(a);
          continue;
        }
        set[a] = 1;
        sph::Vec<D> sum = sph::Vec<D>::Zero();
        double w_sum = 0;
        ahead(a, [&](std::uint32_t b) {
          const double w = sph::Wendland<D>::value((p.x[a] - p.x[b]).norm(), p.h[a]);
          sum += w * p.v[b];
          w_sum += w;
        });
        if (w_sum == 0.0) continue;
        const sph::Vec<D> v = sum / w_sum;
        if (v == p.v[a]) continue;
        sim.touched(a);
        momentum += p.m[a] * (v[0] - p.v[a][0]);
        energy += 0.5 * p.m[a] * (v.squaredNorm() - p.v[a].squaredNorm());
        p.v[a] = v;
      }
      // Over the ranks: how many wait, and how many this round set.
      std::vector<double> counts = {static_cast<double>(waiting.size()), static_cast<double>(pending.size() - waiting.size())};
      comm.sum(counts);
      pending.swap(waiting);
      sim.refresh_halo(p.v);
      sim.refresh_halo(set);
      if (counts[0] == 0) break;
      // The foremost particle still waiting has nothing ahead of it waiting: never reached.
      if (counts[1] == 0) throw std::logic_error("the outflow buffer's velocities: a round set none");
    }
    std::vector<double> change = {momentum, energy};
    comm.sum(change);
    supplied.momentum += change[0];
    supplied.energy += change[1];
    sph::refresh_ghosts(p);
  }

  bool release_due() const {
    if (stopped_unreleased) return true;
    for (int k : geo.axes)
      if (boundary[k] < inf && boundary[k] + buffer > released[k]) return true;
    return false;
  }

  // The reserve inside the new released box enters: held where beyond a boundary, or all
  // held (`inside_step`: in the step's evaluation, the next step's labels free those inside).
  // Whether any rank's entered. Collective.
  bool release(Simulation<D>& sim, sph::ParticleSet<D>& p, bool inside_step) {
    stopped_unreleased = false;
    for (int k : geo.axes) released[k] = boundary[k] < inf ? boundary[k] + buffer + chunk : inf;
    std::vector<std::uint32_t> enter, stay;
    // Material behind the outflow boundary never enters (it stays in the reserve, at rest).
    const double behind = outflow - buffer;
    for (std::uint32_t a = 0; a < reserve.n_real; ++a)
      (beyond_released(reserve.x[a]) || reserve.x[a][0] < behind ? stay : enter).push_back(a);
    if (!sim.comm().any(!enter.empty())) return false;
    sph::ParticleSet<D> in = sph::subset(reserve, enter);
    added += over_ranks(budget_of(in, geo.materials, [](std::size_t) { return true; }), sim.comm());
    reserve = sph::subset(reserve, stay);
    sim.route(in);  // to the ranks that own where it enters
    p.drop_ghosts();
    const std::size_t from = p.n_real;
    sph::append(p, in);
    if (inside_step) std::fill(p.held.begin() + static_cast<long>(from), p.held.end(), inflow_buffer);
    else label_inflow(p, from);
    ++releases;
    return true;
  }

  // The outflow buffer deeper than `buffer` behind the boundary leaves. Whether any rank's
  // left. Collective.
  bool remove_behind(Simulation<D>& sim, sph::ParticleSet<D>& p) {
    cut = outflow - buffer;
    auto leaves = [&](std::size_t a) { return p.held[a] == outflow_buffer && p.x[a][0] < cut; };
    std::vector<std::uint32_t> keep;
    keep.reserve(p.n_real);
    for (std::uint32_t a = 0; a < p.n_real; ++a)
      if (!leaves(a)) keep.push_back(a);
    if (!sim.comm().any(keep.size() < p.n_real)) return false;
    removed += over_ranks(budget_of(p, geo.materials, leaves), sim.comm());
    if (keep.size() < p.n_real) {
      p.drop_ghosts();
      p = sph::subset(p, keep);
    }
    ++cuts;
    return true;
  }

  void sample(const Simulation<D>& sim) {  // collective
    DomainSample s;
    s.t = sim.time();
    for (int k = 0; k < D; ++k) {
      s.front[k] = front[k];
      s.inflow[k] = boundary[k] < inf ? boundary[k] : geo.face[k];
    }
    s.outflow = outflow;
    s.particles = static_cast<double>(sim.comm().sum(std::uint64_t{sim.particles().n_real}));
    const Closure c = closure(sim);
    s.closure_momentum = c.momentum;
    s.closure_energy = c.energy;
    // The front's speed: the least-squares slope over the last `speed_window` (the front
    // moves by whole particles: from one row to the next it jumps).
    double n = 1, st = s.t, sx = s.front[0], stt = s.t * s.t, stx = s.t * s.front[0];
    for (auto q = samples.rbegin(); q != samples.rend() && q->t >= s.t - speed_window; ++q) {
      n += 1;
      st += q->t;
      sx += q->front[0];
      stt += q->t * q->t;
      stx += q->t * q->front[0];
    }
    const double den = n * stt - st * st;
    s.speed = n >= 3 && den > 0 ? (n * stx - st * sx) / den : 0.0;
    samples.push_back(s);
    next_sample = (std::floor(sim.time() / sample_interval + 1e-9) + 1) * sample_interval;
  }
};

}  // namespace ignis
