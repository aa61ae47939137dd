// One simulation: the particles of a scene, its materials and boundaries, the neighbour search
// and the integrator, stepped as DESIGN's stage list
//   [stages: grid tags -> regularise] -> time step -> neighbours, forces, integrate
//   (sph::advance) -> reaction (I&G sub-steps) -> boundaries/ghosts -> observers
// with the same guards for every caller (`ignis run`, `ignis info`, the verification
// problems, the tests and the benchmarks): an unphysical state (NaN, c^2 < 0) or a step
// collapse stops it with the reason. Observers (gauges, progress, pairing, snapshots) see the
// state after each step and change nothing.
#pragma once
#include <fmt/format.h>

#include <algorithm>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "parallel/comm.hpp"
#include "parallel/domain.hpp"
#include "particles/time_step.hpp"
#include "src/deck/config.hpp"
#include "src/io/particle_archive.hpp"
#include "src/scene/reaction.hpp"
#include "src/scene/scene.hpp"

namespace ignis {

// The integrator's settings that are not SPH parameters.
struct StepSettings {
  double cfl = 0.3;
  double min_dt_ratio = 1e-4;  // a step below this fraction of the first is a collapse
  long max_steps = 100000000;
  double first_dt = 0;         // an upper bound on the first step (0: none)
  double dt_growth = std::numeric_limits<double>::infinity();  // per step, at most
  double static_alpha = 0.5;   // SAD: alpha = lambda
};

// A time step collapse, or the step limit: the run stops (exit 2) with this message.
struct StepFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// In a distributed run: another rank's step failed (its message), so this one stops too.
struct PeerFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <int D>
class Simulation;

// Sees the simulation at its start, after each step and at its end; changes nothing.
template <int D>
struct Observer {
  virtual ~Observer() = default;
  virtual void started(const Simulation<D>&) {}
  virtual void stepped(const Simulation<D>&) {}
  virtual void finished(const Simulation<D>&) {}
};

// A stage that runs before each step and may change the particle set (the grid's
// tag -> adapt -> regularise); it calls Simulation::reevaluate after changing it.
template <int D>
struct Stage {
  virtual ~Stage() = default;
  virtual void before_step(Simulation<D>&) = 0;
  // Before the first evaluation (the simulation evaluates right after: no reevaluate here).
  virtual void at_start(Simulation<D>&) {}
  // During a step, after the drift and before its evaluation (the ghosts dropped): may
  // append held particles to q (ParticleSet::held), which then join that evaluation, and
  // says whether it did. Adding particles here costs no evaluation of its own.
  virtual bool insert_held(Simulation<D>&, sph::ParticleSet<D>&) { return false; }
  // What the stage carries from one step to the next, for checkpoints.
  virtual void archive(io::Archive&) {}
  // Particles the stage keeps apart from the run's (the moving domain's reserve), each
  // rank its own, or null. A checkpoint holds them beside the run's particles, and a
  // restart on another number of ranks gives each rank a share of them.
  virtual sph::ParticleSet<D>* kept_apart() { return nullptr; }
};

template <int D>
class Simulation {
 public:
  // `reaction`: the deck's reaction settings, applied when enabled and the scene has an
  // explosive to burn.
  // `comm`: the ranks of a distributed run (2D and 3D). The scene is the whole one or this
  // rank's share of it (Scene::whole); either way each rank ends with the particles it owns.
  Simulation(Scene<D> scene, const sph::SphParams& prm, const StepSettings& settings,
             const ReactionConfig& reaction = {}, parallel::Comm comm = {},
             const ParallelSettings& par = {})
      : scene_(std::move(scene)), prm_(prm), settings_(settings), comm_(comm), par_(par) {
    auto& p = scene_.particles;
    prm_.materials = scene_.materials.pair_properties();
    init_dissipation();
    if constexpr (D > 1)
      if (prm_.h_follows_spacing) p.enable_stretch();
    p.record_initial_positions();
    if (reaction.enabled && scene_.reactive_material >= 0) {
      p.F.assign(p.size(), 0.0);
      reaction_.emplace(reaction, scene_.materials[scene_.reactive_material],
                        scene_.reactive_material, rest_energy_of(scene_.reactive_material));
    }
    scene_.materials.derive(p);
    sph::rest_state_of(p, prm_.materials, [this](std::vector<double>& c, std::vector<double>& rho) {
      comm_.min(c);
      comm_.max(rho);
    });
    if constexpr (D > 1) p.evaluated.assign(p.size(), {});  // their reorders re-evaluate at it
    if (comm_.distributed() || par_.decompose_one_rank) distribute();
    particles_initial_ = particles_max_ = n_total_ = count_all();
  }

  void add_stage(std::unique_ptr<Stage<D>> s) { stages_.push_back(std::move(s)); }
  void add_observer(Observer<D>* o) { observers_.push_back(o); }

  // The first evaluation: particles along the curve, neighbours and rates of the initial
  // state. Throws UnphysicalState as a step does.
  void start() {
    for (auto& s : stages_) s->at_start(*this);
    if (domain_) domain_->agree_fields(scene_.particles);  // a stage's new field (held) travels too
    particles_initial_ = particles_max_ = n_total_ = count_all();  // as the stages left them
    sph::sort_and_evaluate(scene_.particles, work_, prm_, scene_.boundaries, derive());
    settle_failures();
    started_ = true;
    for (auto* o : observers_) o->started(*this);
  }

  // A stage changed particle a's state in place: it is no longer known to be at rest (the
  // next evaluation must not skip it, nor keep its P and c).
  void touched(std::size_t a) {
    auto& quiet = work_.rest.quiet;
    if (a < quiet.size()) quiet[a] = 0;
  }

  // A stage's view of the other ranks' particles within the largest kernel's reach (and
  // the skin) of this rank's leaves: the halo after the real particles (no images until the
  // next evaluation), and which positions this rank owns. Collective; one process has no
  // halo and owns everything.
  void fill_halo() {
    if (!domain_) return;
    scene_.particles.drop_ghosts();
    domain_->fill_deep(scene_.particles);
  }
  bool owns(const sph::Vec<D>& x) const { return !domain_ || domain_->owns(x); }
  // A stage's particles apart from the run's to the ranks that own their positions, before
  // they join the run. Collective; one process keeps them.
  void route(sph::ParticleSet<D>& q) {
    if (domain_) domain_->route(q);
  }
  // The halo copies' values of a per-particle field that the real particles changed since
  // the last evaluation. Collective; one process has no halo.
  template <class T>
  void refresh_halo(std::vector<T>& a) {
    sph::refresh_halo(work_.halo, a, scene_.particles.n_real);
  }

  // After a stage changed the particle set: its rates anew.
  void reevaluate() {
    work_.rest.forget();
    sph::sort_and_evaluate(scene_.particles, work_, prm_, scene_.boundaries, derive());
    settle_failures();
  }
  // The same after a stage kept some particles as they were (new particle i < kept.size()
  // is old particle kept[i], the others are new): the kept ones still known at rest are
  // skipped as before, so that a regularisation of a pellet mostly at rest costs one
  // evaluation of what moves, not of everything.
  void reevaluate_keeping(const std::vector<std::uint32_t>& kept) {
    work_.rest.keep(kept, scene_.particles.n_real);
    sph::sort_and_evaluate(scene_.particles, work_, prm_, scene_.boundaries, derive());
    settle_failures();
  }

  // One step, at most to t_limit. Throws UnphysicalState or StepFailure.
  void step(double t_limit) {
    if (!started_) start();
    for (auto& s : stages_) s->before_step(*this);
    auto& p = scene_.particles;
    double dt = comm_.min(sph::stable_dt(p, work_.rates, settings_.cfl));
    if (domain_ && domain_->must_migrate(p, work_.rates, dt, par_.migrate_every)) {
      sph::reorder_and_evaluate(p, work_, prm_, scene_.boundaries, derive(),
                                [this](sph::ParticleSet<D>& q) { domain_->migrate(q); });
      settle_failures();
      dt = comm_.min(sph::stable_dt(p, work_.rates, settings_.cfl));
    }
    if (steps_ == 0 && settings_.first_dt > 0) dt = std::min(dt, settings_.first_dt);
    if (steps_ > 0) dt = std::min(dt, dt_ * settings_.dt_growth);
    if (steps_ == 0) dt_first_ = dt;
    if (!(dt >= settings_.min_dt_ratio * dt_first_))
      throw StepFailure(fmt::format(
          "time step collapse: dt = {:.3e} us < {:g} x the first step ({:.3e} us) at t = "
          "{:.6g} us",
          dt, settings_.min_dt_ratio, dt_first_, t_));
    if (steps_ >= settings_.max_steps)
      throw StepFailure(fmt::format("time.max_steps = {} reached at t = {:.6g} us",
                                    settings_.max_steps, t_));
    dt_ = std::min(dt, t_limit - t_);
    sph::advance(p, work_, prm_, scene_.boundaries, dt_, derive(), [this](sph::ParticleSet<D>& q) {
      bool any = false;
      for (auto& s : stages_) any = s->insert_held(*this, q) || any;
      return any;
    });
    settle_failures();
    t_ += dt_;
    ++steps_;
    if (domain_) domain_->stepped();
    if (reaction_) {
      reaction_->burn(p, work_.neighbours, dt_, t_, comm_, domain_.get());
      sph::refresh_ghosts(p);
    }
    const std::size_t n = n_total_ = count_all();
    particle_time_ += dt_ * static_cast<double>(n);
    particle_steps_ += static_cast<double>(n);
    particles_max_ = std::max(particles_max_, n);
    for (auto* o : observers_) o->stepped(*this);
  }

  // Steps until t_end, or until `stop` says so after a step.
  template <class Stop>
  void run_until(double t_end, Stop&& stop) {
    if (!started_) start();
    while (t_ < t_end * (1 - 1e-12)) {
      step(t_end);
      if (stop(*this)) break;
    }
  }
  void run_until(double t_end) {
    run_until(t_end, [](const Simulation&) { return false; });
  }

  // The run's state (a checkpoint): the particles, what the last step hands the next, the
  // clock and the burn's history. Loaded into a simulation built from the same deck, it
  // continues the run bit for bit. The materials, boundaries and settings are the deck's.
  // A distributed run's checkpoint holds no particles and no workspace: its particles are
  // in a file of their own, which every rank writes together (write_checkpoint_particles)
  // with each rank's exact state after them (particles, workspace, decomposition). On as
  // many ranks as wrote it, each rank takes its state back and the run continues bit for
  // bit; on any other number each reads a share of the particles
  // (set_checkpoint_directory first), the ranks split them and evaluate the rates anew at
  // their recorded state (reorder_and_evaluate), so the continued run is the uninterrupted
  // one to round-off. A serial checkpoint loads so on several ranks too.
  void archive(io::Archive& a) {
    bool apart = a.is_loading() ? false : domain_ != nullptr;  // the particles in their file
    a & apart;
    sph::ParticleSet<D> loaded;
    sph::StepWorkspace<D> workspace;
    std::uint64_t tag = steps_;
    if (apart) a & particles_file_ & tag & apart_files_ & held_back_total_;
    else if (!a.is_loading()) a & scene_.particles & work_;
    else a & loaded & workspace;
    a & t_ & dt_ & dt_first_ & particle_time_ & particle_steps_ & particles_initial_ & particles_max_ & steps_;
    bool burning = reaction_.has_value();
    a & burning;
    if (burning != reaction_.has_value())
      throw std::runtime_error("checkpoint: the reaction differs from the deck's");
    if (reaction_) a & *reaction_;
    for (auto& s : stages_) {
      s->archive(a);
      if (auto* q = s->kept_apart(); q && !apart) a & *q;
    }
    if (!a.is_loading()) return;
    started_ = true;
    const bool split = comm_.distributed() || par_.decompose_one_rank;
    if (!apart && !split) {
      scene_.particles = std::move(loaded);
      work_ = std::move(workspace);
      n_total_ = scene_.particles.n_real;
      return;
    }
    if (!apart) held_back_total_ = workspace.held_back;
    if (apart) {
      if constexpr (D > 1) {
        const std::string file = checkpoint_dir_ + "/" + particles_file_;
        // On as many ranks as wrote it: each rank as it was, bit for bit.
        if (auto state = split ? parallel::Domain<D>::read_rank_state(comm_, file, tag) : std::nullopt) {
          io::Archive r = io::Archive::loading(std::move(*state));
          r & scene_.particles & work_;
          auto d = std::make_unique<parallel::Domain<D>>(comm_, r, par_.imbalance, weights(), periodic_axes());
          work_.halo = d.get();
          domain_ = std::move(d);
          load_kept_apart(tag, true);
          n_total_ = count_all();
          return;
        }
        loaded = parallel::Domain<D>::read_particles(comm_, file, scene_.particles, tag);
        load_kept_apart(tag, false);
      }
    }
    scene_.whole = !apart || !comm_.distributed();  // a share each, or every particle
    scene_.particles = std::move(loaded);
    domain_.reset();
    work_ = sph::StepWorkspace<D>{};
    if (comm_.root()) work_.held_back = held_back_total_;  // the ledger's, summed over the ranks
    if (split) distribute();
    if (!apart && domain_)  // a serial checkpoint's: every rank loaded them all
      for (auto& s : stages_)
        if (auto* q = s->kept_apart()) keep_owned(*q);
    n_total_ = count_all();
    sph::reorder_and_evaluate(scene_.particles, work_, prm_, scene_.boundaries, derive(),
                              [](sph::ParticleSet<D>&) {});
    settle_failures();
  }
  // Before a distributed run's checkpoint: every rank's particles into one file in `dir`,
  // named for this step (the checkpoint then names it), and each stage's particles kept
  // apart into one of their own. Collective.
  void write_checkpoint_particles(const std::string& dir) {
    if (!domain_) return;
    particles_file_ = fmt::format("checkpoint-{}.particles", steps_);
    io::Archive state = io::Archive::saving();  // what restores this rank exactly
    state & scene_.particles & work_;
    domain_->archive(state);
    domain_->write_particles(dir + "/" + particles_file_, scene_.particles, static_cast<std::uint64_t>(steps_),
                             state.bytes());
    apart_files_.clear();
    for (std::size_t k = 0; k < stages_.size(); ++k) {
      auto* q = stages_[k]->kept_apart();
      if (!q) continue;
      apart_files_.push_back(fmt::format("checkpoint-{}.stage-{}.particles", steps_, k));
      io::Archive mine = io::Archive::saving();
      mine & *q;
      domain_->write_particles(dir + "/" + apart_files_.back(), *q, static_cast<std::uint64_t>(steps_), mine.bytes());
    }
    held_back_total_ = held_back_over_ranks();
  }
  // What the integrator withheld from held particles (StepWorkspace::held_back), summed
  // over the ranks. Collective.
  sph::HeldBack<D> held_back_over_ranks() const {
    sph::HeldBack<D> b = work_.held_back;
    if (!comm_.distributed()) return b;
    std::vector<double> v(b.momentum.data(), b.momentum.data() + D);
    v.push_back(b.energy);
    comm_.sum(v);
    for (int k = 0; k < D; ++k) b.momentum[k] = v[k];
    b.energy = v[D];
    return b;
  }
  // Where a checkpoint to be loaded keeps its particles (a distributed run's).
  void set_checkpoint_directory(std::string dir) { checkpoint_dir_ = std::move(dir); }
  // The files of the last checkpoint's particles (none: a serial run's).
  std::vector<std::string> checkpoint_particles() const {
    std::vector<std::string> files = apart_files_;
    if (!particles_file_.empty()) files.insert(files.begin(), particles_file_);
    return files;
  }

  // Every observer finishes, also when one fails (a full disk): the first failure is
  // rethrown after the others had their turn.
  void finish() {
    std::exception_ptr first;
    for (auto* o : observers_) {
      try {
        o->finished(*this);
      } catch (...) {
        if (!first) first = std::current_exception();
      }
    }
    if (first) std::rethrow_exception(first);
  }

  const sph::ParticleSet<D>& particles() const { return scene_.particles; }
  sph::ParticleSet<D>& particles() { return scene_.particles; }
  const Scene<D>& scene() const { return scene_; }
  const MaterialTable& materials() const { return scene_.materials; }
  const sph::SphParams& params() const { return prm_; }
  const sph::StepWorkspace<D>& work() const { return work_; }
  // The curve the particles are sorted along from the next sort (an adaptive stage's forest's).
  void sort_along(const sph::CurveFrame<D>& frame) { work_.curve = frame; }
  const std::optional<Reaction>& reaction() const { return reaction_; }
  const parallel::Comm& comm() const { return comm_; }
  // The decomposition of a distributed run (null: serial).
  const parallel::Decomposition<D>* decomposition() const { return domain_.get(); }
  // The real particles of all ranks after the last step.
  std::size_t particles_total() const { return n_total_; }
  double time() const { return t_; }
  double dt() const { return dt_; }
  long steps() const { return steps_; }
  // The scene's particle count, the largest after any step, the sum over steps.
  std::size_t particles_initial() const { return particles_initial_; }
  std::size_t particles_max() const { return particles_max_; }
  double particle_steps() const { return particle_steps_; }
  // The time mean of the particle count.
  double particles_mean() const {
    return t_ > 0 ? particle_time_ / t_ : static_cast<double>(n_total_);
  }

 private:
  // A distributed checkpoint's particles kept apart by the stages, from their files: each
  // rank's own (`exact`: on as many ranks as wrote them) or a share. Collective.
  void load_kept_apart(std::uint64_t tag, bool exact) {
    if constexpr (D > 1) {
      std::size_t k = 0;
      for (auto& s : stages_) {
        auto* q = s->kept_apart();
        if (!q) continue;
        if (k >= apart_files_.size()) throw std::runtime_error("checkpoint: the stages differ from the deck's");
        const std::string file = checkpoint_dir_ + "/" + apart_files_[k++];
        if (exact) {
          auto state = parallel::Domain<D>::read_rank_state(comm_, file, tag);
          if (!state) throw io::OutputError("--restart: " + file + " was written on another number of ranks");
          io::Archive r = io::Archive::loading(std::move(*state));
          r & *q;
        } else {
          *q = parallel::Domain<D>::read_particles(comm_, file, scene_.particles, tag);
        }
      }
    }
  }
  void keep_owned(sph::ParticleSet<D>& q) const {
    std::vector<std::uint32_t> mine;
    for (std::uint32_t a = 0; a < q.n_real; ++a)
      if (owns(q.x[a])) mine.push_back(a);
    q = sph::subset(q, mine);
  }
  std::size_t count_all() const {  // collective
    const auto n = static_cast<std::uint64_t>(scene_.particles.n_real);
    return static_cast<std::size_t>(comm_.sum(n));
  }
  // In a distributed run a failing state is kept until the step's end, where every rank
  // learns of it (settle_failures): thrown at once, it would leave the other ranks waiting
  // in the step's next exchange.
  auto derive() {
    return [this](sph::ParticleSet<D>& q, const std::uint8_t* unchanged) {
      if (!comm_.distributed()) return scene_.materials.derive(q, unchanged);
      try {
        scene_.materials.derive(q, unchanged);
      } catch (const UnphysicalState&) {
        if (!failure_) failure_ = std::current_exception();
      }
    };
  }
  // Every rank throws when one failed: that one its own error, the others a PeerFailure
  // with its message. Collective.
  void settle_failures() {
    if (!comm_.distributed() || !comm_.any(failure_ != nullptr)) return;
    std::string what;
    if (failure_) {
      try {
        std::rethrow_exception(failure_);
      } catch (const std::exception& e) {
        what = e.what();
      }
    }
    const int first = comm_.min_location(failure_ ? 0.0 : 1.0).second;
    what = comm_.broadcast(what, first);
    if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
    throw PeerFailure(fmt::format("rank {}: {}", first, what));
  }
  void distribute() {
    if constexpr (D == 1) {
      throw std::invalid_argument(
          "a 1D run is not distributed (its 10^3-10^4 particles run in seconds on one core): "
          "run it on one rank, and spread a 1D study's cases with ignis sweep --jobs or --launcher");
    } else {
      auto& p = scene_.particles;
      std::array<double, D> lo, hi;
      double h_max = 0;
      const bool whole = scene_.whole;
      for (int k = 0; k < D; ++k) {
        lo[k] = std::numeric_limits<double>::infinity();
        hi[k] = -lo[k];
      }
      // The box holds the stages' particles kept apart too (a restart's reserve, which
      // enters later): beyond it they would all fall in its last leaves.
      auto cover = [&](const sph::ParticleSet<D>& q) {
        for (std::size_t a = 0; a < q.n_real; ++a) {
          h_max = std::max(h_max, q.h[a]);
          for (int k = 0; k < D; ++k) {
            lo[k] = std::min(lo[k], q.x[a][k]);
            hi[k] = std::max(hi[k], q.x[a][k]);
          }
        }
      };
      cover(p);
      for (auto& s : stages_)
        if (const auto* q = s->kept_apart()) cover(*q);
      std::vector<double> down(lo.begin(), lo.end()), up(hi.begin(), hi.end());
      down.push_back(-h_max);
      comm_.min(down);
      comm_.max(up);
      for (int k = 0; k < D; ++k) {
        lo[k] = down[k];
        hi[k] = up[k];
      }
      h_max = -down[D];
      for (const auto& per : scene_.boundaries.periodic) {
        lo[per.axis] = per.lo;
        hi[per.axis] = per.hi;
      }
      auto d = std::make_unique<parallel::Domain<D>>(comm_, lo, hi, 2.0 * h_max * 1.05, par_.imbalance, weights(),
                                                     periodic_axes());
      d->distribute(p, whole);
      work_.halo = d.get();
      work_.sort_interval = 0;  // the migrations reorder
      domain_ = std::move(d);
    }
  }
  std::array<bool, D> periodic_axes() const {
    std::array<bool, D> on{};
    for (const auto& per : scene_.boundaries.periodic) on[per.axis] = true;
    return on;
  }
  parallel::Weights weights() const {
    return {prm_.skip_rest ? par_.weight_at_rest : 1.0, par_.weight_burning};
  }
  // The specific energy of a material's particles at t = 0 (the pellet starts at rest in one
  // state).
  double rest_energy_of(int material) const {
    const auto& p = scene_.particles;
    double e = -std::numeric_limits<double>::infinity();  // a share may hold none of it
    for (std::size_t a = 0; a < p.n_real && std::isinf(e); ++a)
      if (p.material[a] == material) e = p.e[a];
    e = comm_.max(e);
    if (std::isinf(e)) throw std::invalid_argument("the scene has no particle of its reactive material");
    return e;
  }
  void init_dissipation() {
    const auto& d = prm_.dissipation;
    auto& p = scene_.particles;
    for (std::size_t a = 0; a < p.size(); ++a) {
      switch (d.mode) {
        case sph::Switch::fixed:
          p.alpha[a] = settings_.static_alpha;
          p.lambda[a] = d.conduction;
          break;
        case sph::Switch::variable:
          p.alpha[a] = d.alpha_min;
          p.lambda[a] = d.lambda_min;
          break;
        case sph::Switch::cullen_dehnen:
          p.alpha[a] = 0.0;
          p.lambda[a] = d.conduction;
          break;
      }
    }
  }

  Scene<D> scene_;
  sph::SphParams prm_;
  StepSettings settings_;
  parallel::Comm comm_;
  ParallelSettings par_;
  std::unique_ptr<parallel::Decomposition<D>> domain_;
  std::exception_ptr failure_;
  std::string particles_file_, checkpoint_dir_ = ".";  // a distributed checkpoint's particles
  std::vector<std::string> apart_files_;  // and its stages' particles kept apart
  sph::HeldBack<D> held_back_total_;      // the workspace's, over the ranks, at that checkpoint
  sph::StepWorkspace<D> work_;
  std::optional<Reaction> reaction_;
  std::vector<std::unique_ptr<Stage<D>>> stages_;
  std::vector<Observer<D>*> observers_;
  bool started_ = false;
  double t_ = 0, dt_ = 0, dt_first_ = 0, particle_time_ = 0, particle_steps_ = 0;
  std::size_t particles_initial_ = 0, particles_max_ = 0, n_total_ = 0;
  long steps_ = 0;
};

// The step settings and SPH parameters a deck's configuration asks for.
inline StepSettings step_settings(const RunConfig& c) {
  StepSettings s;
  s.cfl = c.cfl;
  s.min_dt_ratio = c.min_dt_ratio;
  s.max_steps = c.max_steps;
  s.static_alpha = c.static_alpha;
  s.first_dt = c.first_dt;
  s.dt_growth = c.dt_growth;
  return s;
}

}  // namespace ignis
