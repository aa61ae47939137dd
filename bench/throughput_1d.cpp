// Particle-steps per second per core of the 1D flyer scene (one thread), with the pieces of a
// step measured apart: neighbour lists, materials, rates, and the whole step.
#include <benchmark/benchmark.h>

#include <omp.h>

#include <memory>

#include "src/driver/simulation.hpp"
#include "src/deck/config.hpp"
#include "src/deck/deck.hpp"
#include "src/scene/flyer_scene.hpp"

namespace {

using namespace ignis;

struct Setup {
  RunConfig cfg;
  std::unique_ptr<Simulation<1>> sim;
  sph::ParticleSet<1> p;  // copies for timing the pieces of a step apart
  sph::StepWorkspace<1> work;
};

// The 50 um flyer at 2.2 km/s on a 4 mm pellet (3,240 particles at d/dx = 40), every
// particle computed (sph.skip_rest = false), advanced 200 steps past impact so the shock
// and dissipation switches are live.
std::unique_ptr<Setup> make_setup(double d_over_dx) {
  omp_set_num_threads(1);  // per core: the deck's default, threads = 1
  const std::string text =
      "[flyer]\nthickness_um = 50\nvelocity_km_s = 2.2\n[pellet]\nlength_mm = 4\n[sph]\nskip_rest = false\n";
  const auto deck = deck::Deck::parse(text, "bench", {"resolution.d_over_dx=" + std::to_string(d_over_dx)});
  auto s = std::make_unique<Setup>();
  s->cfg = make_config(deck);
  s->sim = std::make_unique<Simulation<1>>(make_flyer_scene<1>(s->cfg), s->cfg.sph, step_settings(s->cfg));
  for (int k = 0; k < 200; ++k) s->sim->step(1e300);
  s->p = s->sim->particles();
  s->work = s->sim->work();
  return s;
}

// A whole step of the Simulation: time step, neighbours, rates, integration.
void BM_Step(benchmark::State& st) {
  auto s = make_setup(static_cast<double>(st.range(0)));
  for (auto _ : st) s->sim->step(1e300);
  st.SetItemsProcessed(st.iterations() * static_cast<long>(s->p.size()));
  st.counters["particles"] = static_cast<double>(s->p.size());
  st.counters["neighbours"] = s->work.neighbours.mean();
}
BENCHMARK(BM_Step)->Arg(40)->Arg(160)->Unit(benchmark::kMicrosecond);

void BM_Neighbours(benchmark::State& st) {
  auto s = make_setup(40);
  for (auto _ : st) sph::build_neighbours(s->p, s->work.search, s->work.neighbours);
  st.SetItemsProcessed(st.iterations() * static_cast<long>(s->p.size()));
}
BENCHMARK(BM_Neighbours)->Unit(benchmark::kMicrosecond);

void BM_Materials(benchmark::State& st) {
  auto s = make_setup(40);
  for (auto _ : st) s->sim->materials().derive(s->p);
  st.SetItemsProcessed(st.iterations() * static_cast<long>(s->p.size()));
}
BENCHMARK(BM_Materials)->Unit(benchmark::kMicrosecond);

// Arg: sph.moment_correction off (0) or on (1, the default): what dividing out the lattice
// moment costs the rates.
void BM_Rates(benchmark::State& st) {
  auto s = make_setup(40);
  sph::SphParams prm = s->sim->params();
  prm.moment_correction = st.range(0) != 0;
  for (auto _ : st) sph::compute_rates(s->p, s->work.neighbours, prm, s->work.rates);
  st.SetItemsProcessed(st.iterations() * static_cast<long>(s->p.size()));
}
BENCHMARK(BM_Rates)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
