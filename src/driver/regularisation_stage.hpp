// The stage that regularises the particles onto a uniform lattice of the initial spacing
// every N steps (resolution.regularise_every; coupling/regularise.hpp), before the step's
// time step is taken, and logs what each regularisation did.
#pragma once
#include <fmt/format.h>

#include <chrono>
#include <functional>
#include <string>

#include "coupling/regularise.hpp"
#include "src/driver/burn_rate_watch.hpp"
#include "src/driver/simulation.hpp"
#include "src/driver/step_clock.hpp"

namespace ignis {

template <int D>
struct UniformRegularisation : Stage<D> {
  long every;
  double spacing, h_over_dx;
  std::function<void(const std::string&)> log;
  BurnRateWatch<D> burn_rate;
  StepClock clock;

  UniformRegularisation(long n, double dx, double eta, std::function<void(const std::string&)> l)
      : every(n), spacing(dx), h_over_dx(eta), log(std::move(l)) {}

  void archive(io::Archive& a) override { a & burn_rate; }

  void before_step(Simulation<D>& s) override {
    burn_rate.sample(s, log);
    const bool due = s.steps() > 0 && s.steps() % every == 0;
    clock.tick(due);
    if (!due) return;
    const auto t0 = StepClock::Clock::now();
    burn_rate.regularising(s.steps());
    const std::size_t before = s.particles_total();
    coupling::Sharing<D> share{s.comm(), {}, {}};
    if (s.decomposition()) {
      share.owns = [&s](const sph::Vec<D>& x) { return s.owns(x); };
      share.fill_halo = [&s] { s.fill_halo(); };
    }
    const auto r = coupling::regularise_uniform<D>(s.particles(), spacing, h_over_dx,
                                                   s.scene().boundaries.periodic, share);
    s.reevaluate();
    const double seconds = std::chrono::duration<double>(StepClock::Clock::now() - t0).count();
    log(fmt::format("regularised at step {}, t = {:.6g} us: {} -> {} particles, {:.3e} of kinetic "
                    "energy to heat, {} orphans, {} dropped; {:.3g} s{}",
                    s.steps(), s.time(), before, s.comm().sum(static_cast<long>(s.particles().n_real)), r.kinetic_to_heat, r.orphans,
                    r.dropped, seconds, clock.in_steps(seconds)));
  }
};

}  // namespace ignis
