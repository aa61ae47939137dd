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
#include "src/scene/detonation_front.hpp"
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

// Gauges every 0.1 mm from 0.1 to 2.5 mm, as a deck list.
std::string gauges_every_tenth() {
  std::string list = "gauges.positions_mm=[";
  for (int k = 1; k <= 25; ++k) list += fmt::format("{}{:.1f}", k > 1 ? "," : "", 0.1 * k);
  return list + "]";
}

TEST(Reaction, DetectsDetonationAndItsRunDistance) {
  // The report's rule (reaction.detonation = first_burnt): gauges every 0.1 mm record F; the
  // first to see complete burn (F >= 0.999) must sit within one gauge spacing of the
  // detector's L_run, which comes from the first particle to reach F = 1 - an independent
  // reading of the same event.
  std::vector<std::string> depths;
  for (int k = 1; k <= 25; ++k) depths.push_back(fmt::format("{:.1f}", 0.1 * k));
  std::string list = "gauges.positions_mm=[";
  for (std::size_t k = 0; k < depths.size(); ++k) list += (k ? "," : "") + depths[k];
  list += "]";
  const std::string dir = test::fresh_dir("detonates");
  const auto out = test::run_deck(kReactiveDeck, {"resolution.d_over_dx=10", list,
                                                  "flyer.velocity_km_s=2.8",
                                                  "reaction.detonation=first_burnt"},
                                  dir);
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

TEST(Reaction, FrontRuleFindsWhereTheShockReachesTheDetonationSpeed) {
  // The default rule: the front on the axis at 0.95 D_CJ over 0.1 mm. An independent
  // reading: the shock's arrival (1 GPa) at gauges every 0.1 mm gives the speed over each
  // 0.1 mm; L_run must lie within one gauge spacing of the first gauge interval from which
  // on every interval runs at 0.95 D_CJ or faster, and the first-F = 1 depth, kept beside
  // it, is shallower (full burn first appears behind the shock, PHYSICS-NOTES).
  const std::string dir = test::fresh_dir("front_rule");
  const auto out = test::run_deck(kReactiveDeck, {"resolution.d_over_dx=10",
                                                  gauges_every_tenth(),
                                                  "flyer.velocity_km_s=2.8"},
                                  dir);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const io::Json s = summary_of(dir);
  ASSERT_TRUE(s.at("detonated").boolean());
  const double L_run = s.at("L_run_mm").number();
  const io::Json& rx = s.at("reaction");
  const double D_CJ = rx.at("D_CJ_mm_us").number();
  EXPECT_NEAR(D_CJ, materials::chapman_jouguet(materials::hns4(materials::EnergyForm::standard,
                                                             materials::LowDensityCorrection::power),
                                               rx.at("e0_kJ_g").number()).D,
              1e-9);
  const auto g = diagnostics::read_gauges_csv(dir + "/gauges.csv");
  std::vector<double> arrival;
  for (const auto& P : g.P) arrival.push_back(diagnostics::arrival_time(g.t, P, 1.0));
  std::size_t from = arrival.size();  // the first interval of the fast run to the end
  for (std::size_t k = arrival.size() - 1; k-- > 0;) {
    if (arrival[k] < 0 || arrival[k + 1] < 0) break;
    if (0.1 / (arrival[k + 1] - arrival[k]) < 0.95 * D_CJ) break;
    from = k;
  }
  ASSERT_LT(from, arrival.size() - 2) << "the gauges never saw a detonation";
  const double gauge_L = 0.1 * static_cast<double>(from + 1) + 0.05;  // the interval's centre
  std::printf("front rule: L_run %.4f mm, gauges %.4f mm, first F = 1 at %.4f mm\n", L_run,
              gauge_L, rx.at("first_burnt").at("L_run_mm").number());
  EXPECT_NEAR(L_run, gauge_L, 0.1);
  EXPECT_LT(rx.at("first_burnt").at("L_run_mm").number(), L_run);
}

// The default resolution mode (ahead) carries a detonation through to the end of the run
// and agrees with standard SPH: 50 um at 2.8 km/s, d/dx = 20, to 0.8 us. Measured: L_run
// 0.69125 against 0.69625 mm, the 0.5 mm gauge's peak 17.358 against 17.361 GPa (0.02 %; 1 %
// asserted). L_run moves in steps of 5 um on a perturbation of a few 1e-5: standard SPH
// alone gives 0.69625 at 2.8 and 2.79995 km/s and 0.69125 at 2.80005 (mode ahead differs
// from it by 1e-4 in the gauges), so two steps are asserted.
TEST(Reaction, AdaptiveRunCarriesADetonationToTheEnd) {
  double L_run[2], peak[2];
  for (int k = 0; k < 2; ++k) {
    const std::string dir = test::fresh_dir(k ? "reactive_ahead" : "reactive_standard");
    const auto out = test::run_deck(kReactiveDeck,
                                    {"resolution.d_over_dx=20", "flyer.velocity_km_s=2.8",
                                     k ? "resolution.mode=ahead" : "resolution.mode=standard"},
                                    dir);
    ASSERT_EQ(out.exit_code, 0) << out.exit;
    const auto s = summary_of(dir);
    L_run[k] = s.at("L_run_mm").number();
    const auto g = diagnostics::read_gauges_csv(dir + "/gauges_max.csv");
    peak[k] = *std::max_element(g.P[1].begin(), g.P[1].end());
  }
  std::printf("ahead against standard: L_run %.5f / %.5f mm, 0.5 mm peak %.3f / %.3f GPa\n", L_run[1],
              L_run[0], peak[1], peak[0]);
  EXPECT_NEAR(L_run[1], L_run[0], 0.0101);
  EXPECT_NEAR(peak[1], peak[0], 0.01 * peak[0]);
}

// The same run with the burnt products coarsened behind the detonation
// (resolution.coarsen_burnt = true: merged by the cells of their initial positions, the 1D
// moment taken by sides at the seams). Each gauge from 0.5 mm on, from 1 ns after its peak
// to the end, against standard SPH's sample by sample. Measured: L_run 0.69125 against
// 0.69625 mm, peaks within 0.7 %, behind them 3.9 % rms of the peak at the worst gauge and
// 6.0 % at most. Asserted: L_run within two steps, peaks within 2 %, behind them 6 % rms and
// 10 % at most. Onto a lattice instead they were 6.5 % rms and 13.9 % at most, and at d/dx
// = 40 to 80 the products' pressure jumped by 20-50 % from one particle to the next; before
// their level was read right, this run ended with c^2 < 0 at 0.50 us.
TEST(Reaction, CoarsenedProductsCarryTheTaylorWave) {
  std::string dirs[2];
  for (int k = 0; k < 2; ++k) {
    dirs[k] = test::fresh_dir(k ? "reactive_coarsened" : "reactive_standard_tw");
    std::vector<std::string> sets = {"resolution.d_over_dx=20", "flyer.velocity_km_s=2.8",
                                     "gauges.positions_mm=[0.5, 0.7, 0.9, 1.5, 2.0]",
                                     k ? "resolution.mode=ahead" : "resolution.mode=standard"};
    if (k) sets.push_back("resolution.coarsen_burnt=true");
    const auto out = test::run_deck(kReactiveDeck, sets, dirs[k]);
    ASSERT_EQ(out.exit_code, 0) << out.exit;
  }
  EXPECT_NEAR(summary_of(dirs[1]).at("L_run_mm").number(), summary_of(dirs[0]).at("L_run_mm").number(), 0.0101);
  const auto ref = diagnostics::read_gauges_csv(dirs[0] + "/gauges.csv");
  const auto run = diagnostics::read_gauges_csv(dirs[1] + "/gauges.csv");
  ASSERT_EQ(ref.names, run.names);
  int compared = 0;
  for (std::size_t g = 0; g < ref.P.size(); ++g) {
    if (std::stod(ref.names[g]) < 0.5) continue;
    const auto& a = ref.P[g];
    const auto& b = run.P[g];
    const std::size_t n = std::min(a.size(), b.size());
    const std::size_t at_peak = static_cast<std::size_t>(std::max_element(a.begin(), a.end()) - a.begin());
    const double peak = a[at_peak];
    EXPECT_NEAR(*std::max_element(b.begin(), b.end()), peak, 0.02 * peak) << "gauge " << ref.names[g];
    const double dt = ref.t[1] - ref.t[0];
    double sum = 0, worst = 0;
    std::size_t count = 0;
    for (std::size_t i = at_peak + static_cast<std::size_t>(std::ceil(1e-3 / dt)); i < n; ++i, ++count) {
      const double d = std::abs(a[i] - b[i]) / peak;
      sum += d * d;
      worst = std::max(worst, d);
    }
    if (count == 0) continue;
    ++compared;
    EXPECT_LT(std::sqrt(sum / count), 0.06) << "gauge " << ref.names[g];
    EXPECT_LT(worst, 0.10) << "gauge " << ref.names[g];
  }
  EXPECT_GE(compared, 3);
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
  // d = 50 um at d/dx = 10: its critical velocity (criterion f_d > 0, the front rule) is
  // 2.26 km/s (measured by bisection to 0.0125 km/s: ignis sweep
  // examples/1d/flyer_reactive.toml --critical flyer.velocity_km_s=1.5:3.2 --tol 0.0125
  // --set resolution.d_over_dx=10). The report's Table 5.1 has 2.2: at 5 h per flyer
  // thickness the smeared front loses the pulse's peak. Both ends are 0.25 km/s from it.
  auto detonates = [](double v) {
    const std::string dir = test::fresh_dir(fmt::format("bracket_{}", v));
    const auto out = test::run_deck(kReactiveDeck, {"resolution.d_over_dx=10",
                                                    fmt::format("flyer.velocity_km_s={}", v)},
                                    dir);
    EXPECT_EQ(out.exit_code, 0) << out.exit;
    return summary_of(dir).at("f_d").number() > 0;
  };
  EXPECT_FALSE(detonates(2.0));
  EXPECT_TRUE(detonates(2.5));
}

// The detonation's speed between the run's two gauges, `apart` mm apart: the times at which
// each first reaches 10 GPa (below the spike, above anything ahead of the wave).
double speed_between_gauges(const std::string& dir, double apart) {
  const auto table = diagnostics::read_gauges_csv(dir + "/gauges.csv");
  const double t1 = diagnostics::arrival_time(table.t, table.P[0], 10.0);
  const double t2 = diagnostics::arrival_time(table.t, table.P[1], 10.0);
  EXPECT_GT(t1, 0.0);
  EXPECT_GT(t2, t1);
  return apart / (t2 - t1);
}

TEST(Reaction, SteadyDetonationReachesTheChapmanJouguetState) {
  // A 100 um flyer at 2.5 km/s detonates within 0.25 mm; by 1.5-2.5 mm the wave is a
  // steady, unsupported detonation. Its front speed, timed between Lagrangian gauges at
  // 10 GPa (below the spike, above anything ahead), and the pressure at its sonic point
  // (where u + c falls to the measured D behind the spike: the CJ condition) must match the
  // CJ state of the products' JWL from ignis' own solver to 1 %. Measured at d/dx = 60:
  // D -0.22 %, P -0.07 % (stop 27's alpha = 1, h = 2 dx: D -0.03 %, P +0.81 %; d/dx = 40:
  // D +0.24 %, P +1.2 %; d/dx = 80: D -0.10 %, P +0.93 %);
  // with the report's viscosity (dissipation.expansion = none) D was 1.8 % fast at d/dx = 20
  // (an expansion shock from the strong to the weak point behind the reaction zone; the
  // next test), so the test runs at 60.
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
  const double D = speed_between_gauges(dir, 1.0);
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
  std::printf("CJ state: D / D_CJ - 1 = %+.2f %%, P_sonic / P_CJ - 1 = %+.2f %%\n", 100 * (D / cj.D - 1),
              100 * (P_sonic / cj.P - 1));
  EXPECT_NEAR(P_sonic, cj.P, 0.01 * cj.P) << "CJ P = " << cj.P;
}

TEST(Reaction, DissipationInExpansionHoldsACoarseDetonationAtTheCjSpeed) {
  // At 5 um spacing (d = 50 um, d/dx = 10) the report's viscosity, on approaching pairs
  // only, lets the products behind the reaction zone jump from the strong point of the
  // wave's Rayleigh line straight to its weak, supersonic point: an expansion shock across
  // the sonic point, which no dissipation opposes, and the detonation runs fast: +0.9 %
  // (+1.7 % at the stop-27 alpha = 1, h = 2 dx; docs/physics.md, "The detonation's sonic
  // point"). With the expansion term in the products a Taylor wave follows a CJ detonation.
  // Its speed, timed between Lagrangian gauges at 10 GPa over 3.0-5.8 mm (measured -0.27 %;
  // the front fit of bench/shock_capture.py detonation also -0.27 %), must be within 0.5 %
  // of D_CJ, issue 10's target at this spacing; without the term the run fails.
  const std::string dir = test::fresh_dir("cj_coarse");
  const auto out = test::run_deck(kReactiveDeck,
                                  {"resolution.d_over_dx=10", "flyer.velocity_km_s=3.0",
                                   "pellet.length_mm=6.5", "time.end_us=1.0",
                                   "gauges.positions_mm=[3.0, 5.8]", "gauges.interval_ns=0.05",
                                   "dissipation.expansion=products"},
                                  dir);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const double D_CJ = summary_of(dir).at("reaction").at("D_CJ_mm_us").number();
  const double D = speed_between_gauges(dir, 2.8);
  std::printf("coarse detonation: D / D_CJ - 1 = %+.3f %%\n", 100 * (D / D_CJ - 1));
  EXPECT_NEAR(D, D_CJ, 0.005 * D_CJ);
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

// The front rule's window is the longer of front_window_mm and front_window_spacings
// spacings: 20 x 10 um = 0.2 mm for 200 um at d/dx = 20, the 0.05 mm floor at d/dx = 80
// (2.5 um), and front_window_mm alone with 0 spacings.
TEST(Reaction, FrontWindowFollowsTheSpacing) {
  auto window = [](const std::vector<std::string>& extra) {
    std::vector<std::string> sets = {"flyer.thickness_um=200"};
    sets.insert(sets.end(), extra.begin(), extra.end());
    return make_config(deck::Deck::parse(kReactiveDeck, "deck", sets)).reaction.front.window;
  };
  EXPECT_DOUBLE_EQ(window({"resolution.d_over_dx=20"}), 0.2);
  EXPECT_DOUBLE_EQ(window({"resolution.d_over_dx=80"}), 0.05);
  EXPECT_DOUBLE_EQ(window({"resolution.d_over_dx=160"}), 0.05);
  EXPECT_DOUBLE_EQ(window({"resolution.d_over_dx=20", "reaction.front_window_spacings=0"}), 0.05);
  EXPECT_DOUBLE_EQ(window({"resolution.d_over_dx=20", "reaction.front_window_mm=0.3"}), 0.3);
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

// The front rule of detonation (src/scene/detonation_front.hpp) on made-up particle sets: a
// 1D column whose particles are "shocked" (P above the front's threshold) up to a depth that
// follows a chosen trajectory.
namespace {

struct FrontColumn {
  ignis::sph::ParticleSet<1> p;
  explicit FrontColumn(double dx, double length) {
    const auto n = static_cast<std::size_t>(length / dx);
    p.resize(n);
    p.n_real = n;
    for (std::size_t a = 0; a < n; ++a) {
      p.x[a][0] = (static_cast<double>(a) + 0.5) * dx;
      p.h[a] = 2 * dx;
      p.material[a] = 1;
    }
    p.record_initial_positions();
  }
  // Particles shallower than X are shocked (P GPa), the rest at rest.
  void shock_to(double X, double P = 5.0) {
    for (std::size_t a = 0; a < p.n_real; ++a) p.P[a] = p.x0[a][0] < X ? P : 0.0;
  }
};

}  // namespace

TEST(DetonationFront, FindsWhereTheSpeedJumpsToTheDetonationSpeed) {
  // The front runs at 0.6 D up to 0.5 mm and at D beyond. The windowed speed (0.05 mm)
  // reaches 0.95 D within one window past 0.5 mm; L_run is the window's centre there, so
  // within a window of 0.5 mm; the jump must then hold over 0.1 mm, which it does.
  const double D = 7.0, dx = 0.001;
  FrontColumn col(dx, 2.0);
  ignis::DetonationFront front({1.0, 0.95, 0.05, 0.1}, D, 1);
  const double t_jump = 0.5 / (0.6 * D);
  for (double t = 0; t < t_jump + 1.0 / D; t += 2e-5) {
    const double X = t < t_jump ? 0.6 * D * t : 0.5 + D * (t - t_jump);
    col.shock_to(X);
    front.observe(col.p, t);
  }
  ASSERT_TRUE(front.detonated());
  EXPECT_NEAR(front.L_run(), 0.5, 0.05);
  EXPECT_NEAR(front.speed(), D, 0.01 * D);
  EXPECT_NEAR(front.t_det(), t_jump, 0.05 / (0.6 * D));
}

TEST(DetonationFront, AFrontThatStallsOrRunsSlowNeverDetonates) {
  const double D = 7.0, dx = 0.001;
  // 0.9 D throughout (a strong shock, below the fraction).
  FrontColumn slow(dx, 2.0);
  ignis::DetonationFront f1({1.0, 0.95, 0.05, 0.1}, D, 1);
  for (double t = 0; t < 1.5 / (0.9 * D); t += 2e-5) {
    slow.shock_to(0.9 * D * t);
    f1.observe(slow.p, t);
  }
  EXPECT_FALSE(f1.detonated());
  EXPECT_NEAR(f1.speed(), 0.9 * D, 0.02 * D);
  // A burst at D to 0.13 mm (fast over 0.08 mm past the first window, less than the 0.1 mm
  // it must hold), then a stall: a face
  // burning out as the shock dies.
  FrontColumn burst(dx, 2.0);
  ignis::DetonationFront f2({1.0, 0.95, 0.05, 0.1}, D, 1);
  for (double t = 0; t < 0.2; t += 2e-5) {
    burst.shock_to(std::min(D * t, 0.13));
    f2.observe(burst.p, t);
  }
  EXPECT_FALSE(f2.detonated());
  // Other materials' particles do not count: a flyer's shocked particles are no front.
  FrontColumn other(dx, 2.0);
  for (auto& m : other.p.material) m = 0;
  ignis::DetonationFront f3({1.0, 0.95, 0.05, 0.1}, D, 1);
  for (double t = 0; t < 0.2; t += 2e-5) {
    other.shock_to(D * t);
    f3.observe(other.p, t);
  }
  EXPECT_FALSE(f3.detonated());
  EXPECT_TRUE(f3.trajectory().empty());
}

// The pressure alternative: a front at 0.9 D (below the speed rule's 0.95) carrying 21 GPa
// from 0.4 mm on (P_CJ 20: a diverging detonation) detonates with front_pressure_fraction =
// 1, L_run within a window of 0.4 mm; with the fraction unset, or carrying 15 GPa, it does
// not. The pressure is the largest within a window behind the front.
TEST(DetonationFront, AFrontAtFullPressureDetonatesBelowTheSpeed) {
  const double D = 7.0, P_CJ = 20.0, dx = 0.001;
  auto run = [&](double fraction, double P_late) {
    FrontColumn col(dx, 2.0);
    ignis::FrontCriterion c{1.0, 0.95, 0.05, 0.1};
    c.pressure_fraction = fraction;
    ignis::DetonationFront front(c, D, 1, P_CJ);
    for (double t = 0; t < 1.2 / (0.9 * D); t += 2e-5) {
      const double X = 0.9 * D * t;
      col.shock_to(X, X < 0.4 ? 5.0 : P_late);
      front.observe(col.p, t);
    }
    return front;
  };
  const auto full = run(1.0, 21.0);
  ASSERT_TRUE(full.detonated());
  EXPECT_NEAR(full.L_run(), 0.4, 0.05);
  EXPECT_NEAR(full.trajectory().back().P, 21.0, 1e-12);
  EXPECT_FALSE(run(0.0, 21.0).detonated());
  EXPECT_FALSE(run(1.0, 15.0).detonated());
  EXPECT_EQ(run(0.0, 21.0).trajectory().back().P, 0.0);  // not measured without the rule
}

TEST(DetonationFront, ASpacingThatDoesNotDivideTheWindowStillGivesTheSpeed) {
  // 7.5 um particles (a coarse 2D run) against a 0.05 mm window: the speed is taken from the
  // last point at least a window behind, so it is there and right.
  const double D = 7.0, dx = 0.0075;
  FrontColumn col(dx, 2.0);
  ignis::DetonationFront front({1.0, 0.95, 0.05, 0.1}, D, 1);
  for (double t = 0; t < 0.2; t += 2e-5) {
    col.shock_to(D * t);
    front.observe(col.p, t);
  }
  EXPECT_NEAR(front.speed(), D, 0.02 * D);
  ASSERT_TRUE(front.detonated());
  EXPECT_LT(front.L_run(), 0.05);
}
