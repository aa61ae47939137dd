// Reactive 1D runs: the detonation detector, the velocity bracket of a coarse run, the
// Chapman-Jouguet state of a steady detonation, and the F0max presets.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "src/deck/config.hpp"
#include "src/io/json.hpp"
#include "src/materials/detonation.hpp"
#include "tests/test_support.hpp"

using namespace ignis;

namespace {

const char* kReactiveDeck = R"(
[flyer]
thickness_um = 50
velocity_km_s = 2.3
[pellet]
length_mm = 3.0
[reaction]
enabled = true
[time]
end_us = 0.8
[gauges]
positions_mm = [0.02, 0.5]
[output]
snapshots = false
)";

io::Json summary_of(const std::string& dir) {
  return io::Json::parse(test::read_file(dir + "/summary.json"), dir);
}

// Columns of a gauges table (P or F), by gauge.
diagnostics::GaugeTable read_F(const std::string& path) {
  // gauges_F.csv has the layout of gauges.csv with F_ columns: reuse the reader on a copy
  // whose header says P_.
  std::string text = test::read_file(path);
  for (std::size_t k = text.find("F_"); k < text.find('\n'); k = text.find("F_", k)) text[k] = 'P';
  const std::string tmp = path + ".as_P.csv";
  std::ofstream(tmp) << text;
  return diagnostics::read_gauges_csv(tmp);
}

}  // namespace

TEST(Reaction, DetectsDetonationAndItsRunDistance) {
  // Gauges every 0.1 mm record F; the first to see complete burn (F >= 0.999) must sit
  // within one gauge spacing of the detector's L_run, which comes from the first particle
  // to reach F = 1 - an independent reading of the same event.
  std::vector<std::string> depths;
  for (int k = 1; k <= 25; ++k) depths.push_back(fmt::format("{:.1f}", 0.1 * k));
  std::string list = "gauges.positions_mm=[";
  for (std::size_t k = 0; k < depths.size(); ++k) list += (k ? "," : "") + depths[k];
  list += "]";
  const std::string dir = test::fresh_dir("detonates");
  const auto out = test::run_deck(kReactiveDeck, {"resolution.d_over_dx=10", list}, dir);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const io::Json s = summary_of(dir);
  ASSERT_TRUE(s.at("detonated").boolean());
  const double L_run = s.at("L_run_mm").number(), t_det = s.at("t_det_us").number();
  EXPECT_GT(L_run, 0.1);
  EXPECT_LT(L_run, 2.5);
  EXPECT_GT(t_det, 0.0);
  EXPECT_DOUBLE_EQ(s.at("max_F").number(), 1.0);
  EXPECT_NEAR(s.at("f_d").number(), 1.0 / L_run, 1e-9);  // Eq. 5.1 with L0 = 1 mm
  const auto F = read_F(dir + "/gauges_F.csv");
  double first_time = 1e300, first_depth = -1;
  for (std::size_t g = 0; g < F.names.size(); ++g) {
    const double t = diagnostics::arrival_time(F.t, F.P[g], 0.999);
    if (t >= 0 && t < first_time) first_time = t, first_depth = std::stod(F.names[g]);
  }
  ASSERT_GT(first_depth, 0);
  EXPECT_NEAR(first_depth, L_run, 0.1 + 1e-9);
  EXPECT_NEAR(first_time, t_det, 0.03);  // the shock crosses 0.1 mm in ~0.015 us
}

TEST(Reaction, FailureToDetonateGivesNegativeIndicator) {
  const std::string dir = test::fresh_dir("fails");
  const auto out = test::run_deck(kReactiveDeck,
                                  {"resolution.d_over_dx=10", "flyer.velocity_km_s=1.2"}, dir);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const io::Json s = summary_of(dir);
  EXPECT_FALSE(s.at("detonated").boolean());
  EXPECT_TRUE(s.at("L_run_mm").is_null());
  EXPECT_TRUE(s.at("t_det_us").is_null());
  const double max_F = s.at("max_F").number();
  EXPECT_LT(max_F, 1.0);
  EXPECT_NEAR(s.at("f_d").number(), max_F - 1.0, 1e-12);
  EXPECT_LT(s.at("f_d").number(), 0.0);
}

TEST(Reaction, CoarseRunDetonatesAboveAndFailsBelowABracket) {
  // d = 50 um at d/dx = 10: its critical velocity (criterion f_d > 0) is 1.44 km/s
  // (measured by bisection to 0.0125 km/s; 1.87 at d/dx = 20, the report's Table 5.1 has
  // 2.2: coarse runs are the more sensitive). Both ends are 0.25 km/s from it.
  auto detonates = [](double v) {
    const std::string dir = test::fresh_dir(fmt::format("bracket_{}", v));
    const auto out = test::run_deck(kReactiveDeck, {"resolution.d_over_dx=10",
                                                    fmt::format("flyer.velocity_km_s={}", v)},
                                    dir);
    EXPECT_EQ(out.exit_code, 0) << out.exit;
    return summary_of(dir).at("f_d").number() > 0;
  };
  EXPECT_FALSE(detonates(1.2));
  EXPECT_TRUE(detonates(1.7));
}

TEST(Reaction, SteadyDetonationReachesTheChapmanJouguetState) {
  // A 100 um flyer at 2.5 km/s detonates within 0.25 mm; by 1.5-2.5 mm the wave is a
  // steady, unsupported detonation. Its front speed, timed between Lagrangian gauges at
  // 10 GPa (below the spike, above anything ahead), and the pressure at its sonic point
  // (where u + c falls to the measured D behind the spike: the CJ condition) must match the
  // CJ state of the products' JWL from ignis' own solver to 1 %. Measured at d/dx = 60:
  // D -0.03 %, P +0.81 % (d/dx = 40: D +0.24 %, P +1.2 %; d/dx = 80: D -0.10 %, P +0.93 %);
  // at d/dx = 20 D is 1.8 % fast (burning inside the smeared shock: a numerical weak
  // detonation), so the test runs at 60.
  const std::string dir = test::fresh_dir("cj");
  const auto out = test::run_deck(kReactiveDeck,
                                  {"resolution.d_over_dx=60", "flyer.thickness_um=100",
                                   "flyer.velocity_km_s=2.5", "time.end_us=0.4",
                                   "gauges.positions_mm=[1.5, 2.5]", "gauges.interval_ns=0.1",
                                   "output.snapshots=true", "output.snapshot_interval_us=0.4"},
                                  dir);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const auto hns = materials::hns4(materials::EnergyForm::standard,
                                   materials::LowDensityCorrection::power);
  const auto cj = materials::chapman_jouguet(hns, materials::energy_at_pressure(hns.unreacted, 1.6, 0.0));
  const auto table = diagnostics::read_gauges_csv(dir + "/gauges.csv");
  const double t1 = diagnostics::arrival_time(table.t, table.P[0], 10.0);
  const double t2 = diagnostics::arrival_time(table.t, table.P[1], 10.0);
  const double D = 1.0 / (t2 - t1);
  EXPECT_NEAR(D, cj.D, 0.01 * cj.D) << "CJ D = " << cj.D;

  // The last snapshot (t = 0.4 us): walk back from the pressure spike to the sonic point.
  const std::string snap = dir + "/snapshots/0001.h5";
  const auto P = test::read_dataset(snap, "pressure"), c = test::read_dataset(snap, "sound_speed");
  const auto vel = test::read_dataset(snap, "velocity");
  const std::size_t spike = static_cast<std::size_t>(std::max_element(P.begin(), P.end()) - P.begin());
  std::size_t k = spike;
  while (k > 0 && vel[3 * k] + c[k] >= D) --k;  // particles are sorted by x
  const double lo = vel[3 * k] + c[k], hi = vel[3 * (k + 1)] + c[k + 1];
  const double w = (D - lo) / (hi - lo);
  const double P_sonic = P[k] + w * (P[k + 1] - P[k]);
  EXPECT_NEAR(P_sonic, cj.P, 0.01 * cj.P) << "CJ P = " << cj.P;
}

TEST(Reaction, F0maxPresetsFollowTheFlyerThickness) {
  auto F0max = [](double d_um, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> sets = {fmt::format("flyer.thickness_um={}", d_um)};
    sets.insert(sets.end(), extra.begin(), extra.end());
    return make_config(deck::Deck::parse(kReactiveDeck, "deck", sets)).reaction.F0max;
  };
  EXPECT_DOUBLE_EQ(F0max(12.5), 0.21);  // section 5.2.2
  EXPECT_DOUBLE_EQ(F0max(25), 0.13);    // section 5.2.1
  EXPECT_DOUBLE_EQ(F0max(50), 0.08);    // Table 2.2
  EXPECT_DOUBLE_EQ(F0max(200), 0.08);
  EXPECT_DOUBLE_EQ(F0max(10, {"reaction.F0max_preset=tarver_thin"}), 0.18);
  EXPECT_DOUBLE_EQ(F0max(25, {"reaction.F0max=0.12"}), 0.12);  // explicit value wins
}

TEST(Reaction, InertRunConstructsNoReaction) {
  const std::string dir = test::fresh_dir("inert_no_reaction");
  const auto out = test::run_deck(test::kInertDeck, {"resolution.d_over_dx=10", "time.end_us=0.05"}, dir);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const io::Json s = summary_of(dir);
  EXPECT_TRUE(s.at("f_d").is_null());
  EXPECT_TRUE(s.at("reaction").is_null());
  EXPECT_FALSE(std::filesystem::exists(dir + "/gauges_F.csv"));
}

TEST(Reaction, SummaryReportsSubstepStatistics) {
  const std::string dir = test::fresh_dir("substeps");
  const auto out = test::run_deck(kReactiveDeck, {"resolution.d_over_dx=10", "time.end_us=0.3"}, dir);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const io::Json s = summary_of(dir);
  EXPECT_DOUBLE_EQ(s.at("reaction.substeps_max").number(), 1000);
  EXPECT_GE(s.at("reaction.substeps.max").number(), 1);
  EXPECT_GE(s.at("reaction.substeps.mean").number(), 1.0);  // over reacting particle-steps
  EXPECT_LE(s.at("reaction.substeps.mean").number(), s.at("reaction.substeps.max").number());
}

namespace {

// RMS of F_i - (F_{i-1} + F_{i+1})/2 over burning pellet particles (0 < F < 1) of a snapshot,
// whose particles are sorted by x (the 1D order): the particle-to-particle noise of F.
double burn_noise(const std::string& snap) {
  const auto F = test::read_dataset(snap, "burn_fraction");
  const auto mat = test::read_dataset(snap, "material");
  double sum = 0;
  int n = 0;
  for (std::size_t a = 1; a + 1 < F.size(); ++a) {
    if (mat[a - 1] != 1 || mat[a] != 1 || mat[a + 1] != 1 || !(F[a] > 0 && F[a] < 1)) continue;
    const double d = F[a] - 0.5 * (F[a - 1] + F[a + 1]);
    sum += d * d;
    ++n;
  }
  return n ? std::sqrt(sum / n) : 0.0;
}

}  // namespace

TEST(Reaction, BurnRatioSmoothingRemovesParticleNoise) {
  // Section 4.3: F replaced by its Shepard mean over pellet neighbours where that does not
  // lower it. At d/dx = 20, 2.3 km/s, 0.2 us the noise of F falls from 3.2e-3 to 2.3e-4
  // (measured, tools/profile_noise.py); the bound asks for a factor 4. (Smoothed, the same
  // flyer no longer detonates by 0.3 us: the restriction the report saw for thin flyers.)
  auto noise = [](bool smoothing) {
    const std::string dir = test::fresh_dir(fmt::format("smoothing_{}", smoothing));
    const auto out = test::run_deck(kReactiveDeck,
                                    {"resolution.d_over_dx=20", "time.end_us=0.2",
                                     fmt::format("reaction.smoothing={}", smoothing),
                                     "output.snapshots=true", "output.snapshot_interval_us=0.2"},
                                    dir);
    EXPECT_EQ(out.exit_code, 0) << out.exit;
    return burn_noise(dir + "/snapshots/0001.h5");
  };
  const double plain = noise(false), smooth = noise(true);
  EXPECT_GT(plain, 0.0);
  EXPECT_LT(smooth, 0.25 * plain) << "plain " << plain << ", smoothed " << smooth;
}
