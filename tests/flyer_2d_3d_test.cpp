// The flyer scenes in 2D and 3D: a periodic slice against the 1D run, symmetry planes
// against the full domain, conservation, the curved flyer's geometry, and the deck's checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "src/deck/config.hpp"
#include "src/io/json.hpp"
#include "src/scene/flyer_scene.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace ignis;

io::Json summary(const std::string& dir) { return io::Json::parse(test::read_file(dir + "/summary.json")); }

diagnostics::GaugeTable gauges(const std::string& dir) {
  return diagnostics::read_gauges_csv(dir + "/gauges.csv");
}

// The largest difference between two gauge tables over their common samples, relative to
// the largest pressure seen.
double max_gauge_difference(const diagnostics::GaugeTable& a, const diagnostics::GaugeTable& b) {
  double worst = 0, scale = 0;
  for (std::size_t g = 0; g < a.P.size(); ++g)
    for (std::size_t k = 0; k < std::min(a.t.size(), b.t.size()); ++k) {
      worst = std::max(worst, std::abs(a.P[g][k] - b.P[g][k]));
      scale = std::max(scale, std::abs(a.P[g][k]));
    }
  return worst / scale;
}

const std::vector<std::string> kSlice2D = {  // 8 particles across at d/dx = 40
    "scene.kind=flyer_2d", "domain.transverse=periodic", "pellet.width_mm=0.01",
    "resolution.smoothing_length=constant", "output.snapshots=false"};

// A 2D slab 8 particles across, periodic transversely, is the 1D problem. The gauges of the
// two differ by the kernels' discretisation errors: at the shock fronts the 2D Wendland
// kernel on a lattice rings differently (E_a of the 2D run against the 1D one is 0.08 at
// d/dx = 40 and 80 alike: front noise, which does not converge in either), but what the
// flow carries agrees: the arrival time to 1 ns, the plateau behind the shock to 1 % and
// the pressure impulse (what drives initiation) to 1 % at the gauges the pulse has passed
// (0.15 % and 0.5 % when written).
double mean_between(const diagnostics::GaugeTable& g, double t0, double t1) {
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < g.t.size(); ++k)
    if (g.t[k] > t0 && g.t[k] < t1) {
      sum += g.P[0][k];
      ++n;
    }
  return sum / n;
}

double impulse(const diagnostics::GaugeTable& g, std::size_t gauge) {
  double sum = 0;
  for (std::size_t k = 1; k < g.t.size(); ++k)
    sum += 0.5 * (g.P[gauge][k] + g.P[gauge][k - 1]) * (g.t[k] - g.t[k - 1]);
  return sum;
}

TEST(Flyer2D, PeriodicSliceReproducesTheOneDimensionalGauges) {
  const std::string d1 = test::fresh_dir("slice_1d"), d2 = test::fresh_dir("slice_2d");
  // The same h / dx in both (the 1D default is 2, the 2D one 1.5).
  ASSERT_EQ(test::run_deck(test::kInertDeck, {"time.end_us=0.1", "output.snapshots=false",
                                              "resolution.h_over_dx=1.5"}, d1).exit_code, 0);
  auto sets = kSlice2D;
  sets.push_back("time.end_us=0.1");
  ASSERT_EQ(test::run_deck(test::kInertDeck, sets, d2).exit_code, 0);
  const auto one = gauges(d1), two = gauges(d2);
  const auto err = diagnostics::compare_runs(two, one, {1.0, 0.1});
  const double plateau_1d = mean_between(one, 0.012, 0.02), plateau_2d = mean_between(two, 0.012, 0.02);
  std::printf("2D slice vs 1D: Delta_T %.2e us, plateau %.4f vs %.4f GPa, impulse %.5f vs %.5f, "
              "%.5f vs %.5f GPa us\n",
              err.Delta_T, plateau_2d, plateau_1d, impulse(two, 0), impulse(one, 0),
              impulse(two, 1), impulse(one, 1));
  EXPECT_LT(std::abs(err.Delta_T), 0.001);
  EXPECT_NEAR(plateau_2d, plateau_1d, 0.01 * plateau_1d);
  for (std::size_t g : {0u, 1u}) EXPECT_NEAR(impulse(two, g), impulse(one, g), 0.01 * impulse(one, g));
}

const char* kSmallFlyer2D = R"(
[scene]
kind = "flyer_2d"
[flyer]
thickness_um = 50
width_um = 100
velocity_km_s = 2.2
[pellet]
length_mm = 0.2
width_mm = 0.4
[resolution]
d_over_dx = 10
[time]
end_us = 0.05
[gauges]
positions_mm = [0.02, 0.1]
[output]
snapshots = false
)";

// The half domain's mirror ghosts are the full domain's other half: the axis gauges agree
// to the growth of round-off (identical when written; 1e-9 of the peak allows other
// summation orders).
TEST(Flyer2D, HalfDomainMatchesTheFullDomain) {
  const std::string half = test::fresh_dir("half"), full = test::fresh_dir("full");
  ASSERT_EQ(test::run_deck(kSmallFlyer2D, {"domain.symmetry=half"}, half).exit_code, 0);
  ASSERT_EQ(test::run_deck(kSmallFlyer2D, {"domain.symmetry=full"}, full).exit_code, 0);
  const double diff = max_gauge_difference(gauges(half), gauges(full));
  std::printf("half vs full domain: %.3e of the peak\n", diff);
  EXPECT_LT(diff, 1e-9);
  EXPECT_EQ(summary(half).at("steps").number(), summary(full).at("steps").number());
}

// Mass exactly, momentum along the path and energy to round-off: the pair terms are
// antisymmetric and the energy is closed with the work at time-centred velocities; the
// mirror planes do no work and exert no force along x. Measured when written: momentum
// 2.9e-15 (2D) and 7.7e-16 (3D), energy 1.0e-14 in both; the bounds leave 100x for the
// round-off of other compilers and thread counts. The own split of the work
// (sph.work_split = own) moves heat between the two particles of a pair and conserves the
// same (energy 1.4e-14 measured).
TEST(Flyer2D, ConservesMomentumAndEnergyWithSymmetryPlanes) {
  for (const char* split : {"equal", "own"}) {
    const std::string dir = test::fresh_dir(std::string("conserve_2d_") + split);
    ASSERT_EQ(test::run_deck(kSmallFlyer2D,
                             {"domain.symmetry=half", "flyer.strength=kapton_dupont",
                              std::string("sph.work_split=") + split},
                             dir)
                  .exit_code,
              0);
    const auto s = summary(dir);
    EXPECT_LT(s.at("drift").at("mass").number(), 1e-14) << split;
    EXPECT_LT(s.at("drift").at("momentum").number(), 1e-13) << split;
    EXPECT_LT(s.at("drift").at("energy").number(), 1e-12) << split;
  }
}

TEST(Flyer3D, ConservesMomentumAndEnergy) {
  const std::string dir = test::fresh_dir("conserve_3d");
  ASSERT_EQ(test::run_deck(kSmallFlyer2D,
                           {"scene.kind=flyer_3d", "domain.symmetry=quarter", "flyer.width_um=60",
                            "pellet.width_mm=0.12", "pellet.length_mm=0.1", "resolution.d_over_dx=5",
                            "time.end_us=0.02", "flyer.strength=kapton_dupont"},
                           dir)
                .exit_code,
            0);
  const auto s = summary(dir);
  EXPECT_LT(s.at("drift").at("momentum").number(), 1e-13);
  EXPECT_LT(s.at("drift").at("energy").number(), 1e-12);
  // 3D: 113 inside a lattice (4/3 pi 3^3), fewer at the free faces of this small box (78.5)
  EXPECT_GT(s.at("neighbours_mean").number(), 70.0);
  EXPECT_LT(s.at("neighbours_mean").number(), 113.1);
}

// The curved flyer of section 6.3: the flat flyer's thickness and mass, its mid-surface an
// arc of radius R and length W, the front apex on the impact plane.
TEST(FlyerScene, CurvedFlyerKeepsThicknessAndMass) {
  const auto deck = deck::Deck::parse(kSmallFlyer2D, "test", {"flyer.radius_um=118", "flyer.width_um=200", "resolution.d_over_dx=25"});
  const RunConfig cfg = make_config(deck);
  const Scene<2> s = make_flyer_scene<2>(cfg);
  const double d = 0.05, W = 0.2, R = 0.118, centre = -(R + 0.5 * d);
  double mass = 0, apex = -1;
  for (std::size_t a = 0; a < s.bodies[0].second; ++a) {
    const auto& x = s.particles.x[a];
    mass += s.particles.m[a];
    apex = std::max(apex, x[0]);
    const double r = std::hypot(x[0] - centre, x[1]);
    EXPECT_GT(r, R - 0.5 * d);
    EXPECT_LT(r, R + 0.5 * d);
    EXPECT_GE(x[1], 0.0);
  }
  EXPECT_NEAR(mass, s.materials[kFlyerMaterial].rho0() * d * 0.5 * W, 1e-12);  // the half domain's half
  EXPECT_LT(apex, 0.0);
  EXPECT_GT(apex, -d / 25);  // the first layer sits half a spacing behind the apex
}

// The contact core is for 2D and 3D (a 1D column keeps its order); sph.contact_core = false
// turns it off there.
TEST(FlyerDeck, ContactCoreActsIn2DAnd3DOnly) {
  EXPECT_TRUE(make_config(deck::Deck::parse(kSmallFlyer2D, "deck", {})).sph.core.enabled);
  EXPECT_TRUE(make_config(deck::Deck::parse(kSmallFlyer2D, "deck", {"scene.kind=flyer_3d"})).sph.core.enabled);
  EXPECT_FALSE(make_config(deck::Deck::parse(kSmallFlyer2D, "deck", {"sph.contact_core=false"})).sph.core.enabled);
  EXPECT_FALSE(make_config(deck::Deck::parse(test::kInertDeck, "deck", {})).sph.core.enabled);
}

TEST(FlyerDeck, TwoAndThreeDimensionalKeysAreChecked) {
  auto error_of = [](const std::vector<std::string>& sets) -> std::string {
    try {
      make_config(deck::Deck::parse(kSmallFlyer2D, "deck", sets));
    } catch (const deck::DeckError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of({"flyer.width_um=500"}).find("flyer.width_um"), std::string::npos);  // wider than the pellet
  EXPECT_NE(error_of({"scene.kind=flyer_3d", "flyer.radius_um=100"}).find("flyer.radius_um"), std::string::npos);
  EXPECT_NE(error_of({"scene.kind=flyer_1d"}).find("no value in a 1D scene"), std::string::npos);
  EXPECT_NE(error_of({"domain.symmetry=quarter"}).find("full or half in 2D"), std::string::npos);
  EXPECT_NE(error_of({"flyer.radius_um=20"}).find("W/pi"), std::string::npos);
}

}  // namespace

namespace {

// Skipping the region at rest changes nothing: the gauges and every field of the last
// snapshot are bitwise those of the full computation, in 2D with strength and reaction,
// and a good part of the particle-evaluations was skipped (the pellet ahead of the shock:
// 0.54 in 2D and 0.43 in 1D when written with the report's VAD, whose alpha = 0 ahead of
// the shock kept the kernel's numerical precursor from spreading; 0.15 and 0.08 with the
// static alpha = 1 of issue 10, the 1D kernel reaching 4 spacings: > 0.05 is asserted, so
// that the test fails if the skipping stops skipping).
void expect_skipping_changes_nothing(const std::string& deck, std::vector<std::string> sets,
                                     const std::string& name, double min_skipped = 0.05) {
  const std::string on = test::fresh_dir(name + "_skip"), off = test::fresh_dir(name + "_full");
  sets.push_back("output.snapshots=true");
  sets.push_back("output.snapshot_interval_us=1");  // the first and the last
  auto with = sets, without = sets;
  without.push_back("sph.skip_rest=false");
  ASSERT_EQ(test::run_deck(deck, with, on).exit_code, 0);
  ASSERT_EQ(test::run_deck(deck, without, off).exit_code, 0);
  EXPECT_EQ(test::read_file(on + "/gauges.csv"), test::read_file(off + "/gauges.csv"));
  for (const char* field : {"position", "velocity", "density", "energy", "pressure", "alpha",
                            "lambda", "burn_fraction"})
    EXPECT_EQ(test::read_dataset(on + "/snapshots/0001.h5", field),
              test::read_dataset(off + "/snapshots/0001.h5", field))
        << field;
  const double skipped = summary(on).at("rest_skipped_fraction").number();
  std::printf("%s: %.3f of the particle-evaluations skipped\n", name.c_str(), skipped);
  EXPECT_GT(skipped, min_skipped);
  EXPECT_EQ(summary(off).at("rest_skipped_fraction").number(), 0.0);
}

TEST(RestRegion, SkippingChangesNothing2D) {
  expect_skipping_changes_nothing(
      kSmallFlyer2D,
      {"flyer.strength=kapton_dupont", "reaction.enabled=true", "flyer.velocity_km_s=3.5",
       "pellet.length_mm=0.4", "pellet.width_mm=0.8", "time.end_us=0.04", "resolution.mode=standard"},
      "rest_2d");
}

TEST(RestRegion, SkippingChangesNothing1D) {
  expect_skipping_changes_nothing(test::kInertDeck,
                                  {"reaction.enabled=true", "time.end_us=0.05", "resolution.mode=standard"}, "rest_1d");
}

// Re-zoned (mode ahead), the region at rest is coarse, few particles, mostly within reach of
// the band: little is skipped (measured 0.5 % in 2D), and skipping still changes nothing.
TEST(RestRegion, SkippingChangesNothingWhenZoned) {
  expect_skipping_changes_nothing(test::kInertDeck,
                                  {"reaction.enabled=true", "time.end_us=0.05", "resolution.mode=ahead"},
                                  "rest_1d_ahead", 0.0);
}

// What is known at rest follows the particles through the periodic sorts and the
// regularisations (the kept particles' state is unchanged; the new ones are not known at
// rest): in 2D mode ahead with a regularisation every 10 steps, skipping still changes
// nothing. Little is skipped (measured 0.001: the region at rest is coarse and within reach
// of the band, as in 1D above), but something is (> 0 asserted).
TEST(RestRegion, SkippingChangesNothingThroughRegularisations2D) {
  expect_skipping_changes_nothing(
      kSmallFlyer2D,
      {"flyer.strength=kapton_dupont", "reaction.enabled=true", "flyer.velocity_km_s=3.5", "pellet.length_mm=0.4",
       "pellet.width_mm=0.8", "time.end_us=0.04", "resolution.mode=ahead", "resolution.regularise_every=10"},
      "rest_2d_ahead", 0.0);
}

}  // namespace
