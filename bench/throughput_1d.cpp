// Particle-steps per second per core of the 1D flyer scene (one thread), with the pieces of a
// step measured apart: neighbour lists, materials, rates, and the whole step.
#include <benchmark/benchmark.h>

#include "particles/time_step.hpp"
#include "src/deck/config.hpp"
#include "src/deck/deck.hpp"
#include "src/scene/flyer_scene.hpp"

namespace {

using namespace ignis;

struct Setup {
  RunConfig cfg;
  FlyerScene<1> scene;
  sph::StepWorkspace<1> work;
};

// The 50 um flyer at 2.2 km/s, d/dx = 40 on a 4 mm pellet (3,240 particles), advanced
// 200 steps past impact so the shock and dissipation switches are live.
Setup make_setup(double d_over_dx) {
  const std::string text = "[flyer]\nthickness_um = 50\nvelocity_km_s = 2.2\n[pellet]\nlength_mm = 4\n";
  const auto deck = deck::Deck::parse(text, "bench", {"resolution.d_over_dx=" + std::to_string(d_over_dx)});
  Setup s{make_config(deck), {}, {}};
  s.scene = make_flyer_scene<1>(s.cfg);
  auto& p = s.scene.particles;
  for (std::size_t a = 0; a < p.size(); ++a) p.alpha[a] = p.lambda[a] = 0.0;
  auto derive = [&s](sph::ParticleSet<1>& q, const std::uint8_t* same) { s.scene.materials.derive(q, same); };
  sph::sort_and_evaluate(p, s.work, s.cfg.sph, s.scene.boundaries, derive);
  for (int k = 0; k < 200; ++k)
    sph::advance(p, s.work, s.cfg.sph, s.scene.boundaries, sph::stable_dt(p, s.work.rates, s.cfg.cfl),
                 derive);
  return s;
}

void BM_Step(benchmark::State& st) {
  Setup s = make_setup(static_cast<double>(st.range(0)));
  auto& p = s.scene.particles;
  auto derive = [&s](sph::ParticleSet<1>& q, const std::uint8_t* same) { s.scene.materials.derive(q, same); };
  const double dt = sph::stable_dt(p, s.work.rates, s.cfg.cfl);
  for (auto _ : st) sph::advance(p, s.work, s.cfg.sph, s.scene.boundaries, dt, derive);
  st.SetItemsProcessed(st.iterations() * static_cast<long>(p.size()));
  st.counters["particles"] = static_cast<double>(p.size());
  st.counters["neighbours"] = s.work.neighbours.mean();
}
BENCHMARK(BM_Step)->Arg(40)->Arg(160)->Unit(benchmark::kMicrosecond);

void BM_Neighbours(benchmark::State& st) {
  Setup s = make_setup(40);
  for (auto _ : st) sph::build_neighbours(s.scene.particles, s.work.search, s.work.neighbours);
  st.SetItemsProcessed(st.iterations() * static_cast<long>(s.scene.particles.size()));
}
BENCHMARK(BM_Neighbours)->Unit(benchmark::kMicrosecond);

void BM_Materials(benchmark::State& st) {
  Setup s = make_setup(40);
  for (auto _ : st) s.scene.materials.derive(s.scene.particles);
  st.SetItemsProcessed(st.iterations() * static_cast<long>(s.scene.particles.size()));
}
BENCHMARK(BM_Materials)->Unit(benchmark::kMicrosecond);

void BM_Rates(benchmark::State& st) {
  Setup s = make_setup(40);
  for (auto _ : st)
    sph::compute_rates(s.scene.particles, s.work.neighbours, s.cfg.sph, s.work.rates);
  st.SetItemsProcessed(st.iterations() * static_cast<long>(s.scene.particles.size()));
}
BENCHMARK(BM_Rates)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
