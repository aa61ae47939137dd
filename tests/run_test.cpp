// Whole runs: conservation, the run directory, loud failures, and the flyer-pellet contact.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>

#include "src/diagnostics/gauges.hpp"
#include "tests/test_support.hpp"

using namespace ignis;
namespace fs = std::filesystem;

namespace {

double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": ([-+0-9.eE]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) throw std::runtime_error("no " + key + " in summary");
  return std::stod(m[1]);
}

// The flyer's (material 0) front, the pellet's front and the flyer's momentum in a snapshot.
struct Contact {
  double flyer_front, pellet_front, flyer_momentum;
};

Contact read_contact(const std::string& file) {
  const auto pos = test::read_dataset(file, "position"), vel = test::read_dataset(file, "velocity");
  const auto mass = test::read_dataset(file, "mass"), mat = test::read_dataset(file, "material");
  const std::size_t n = mass.size();
  Contact c{-1e300, 1e300, 0};
  for (std::size_t a = 0; a < n; ++a) {
    if (mat[a] == 0) {
      c.flyer_front = std::max(c.flyer_front, pos[3 * a]);
      c.flyer_momentum += mass[a] * vel[3 * a];
    } else {
      c.pellet_front = std::min(c.pellet_front, pos[3 * a]);
    }
  }
  return c;
}

}  // namespace

TEST(Run, ConservesMassMomentumAndEnergy) {
  const std::string dir = test::fresh_dir("conservation");
  const auto out = test::run_deck(test::kInertDeck,
                                     {"resolution.d_over_dx=20", "time.end_us=0.1", "resolution.mode=standard"}, dir);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const std::string s = test::read_file(dir + "/summary.json");
  // Standard SPH (re-zoning conserves mass to round-off, not exactly: Run.AheadZoning...).
  // Mass is carried by fixed particle masses: exact. The pair terms are antisymmetric and
  // the energy update is compatible (particles/time_step.hpp), so momentum and energy
  // change only by round-off: ~1e-16 per step over ~1e3 steps, relative to the impact's
  // momentum and kinetic energy. 1e-11 leaves a margin of 100 over what is measured.
  EXPECT_EQ(json_number(s, "mass"), 0.0);
  EXPECT_LT(json_number(s, "momentum"), 1e-11);
  EXPECT_LT(json_number(s, "energy"), 1e-11);
}

TEST(Run, WritesTheRunDirectory) {
  const std::string dir = test::fresh_dir("run_directory");
  const auto out = test::run_deck(test::kInertDeck,
                                     {"resolution.d_over_dx=10", "time.end_us=0.1",
                                      "gauges.positions_mm=[0.02, 0.05]"},
                                     dir);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  for (const char* f : {"summary.json", "gauges.csv", "log.txt", "snapshots/series.xmf",
                        "snapshots/0000.h5", "snapshots/0002.h5"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  const std::string csv = test::read_file(dir + "/gauges.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t_us,P_0.02mm,P_0.05mm");
  const auto table = diagnostics::read_gauges_csv(dir + "/gauges.csv");
  // 0.1 us sampled every 0.05 ns: 2001 rows including t = 0.
  EXPECT_EQ(table.t.size(), 2001u);
  EXPECT_TRUE(fs::exists(dir + "/gauges_max.csv"));
  const std::string s = test::read_file(dir + "/summary.json");
  EXPECT_NE(s.find("\"exit\": \"ok\""), std::string::npos);
  EXPECT_NE(s.find("\"thickness_um\": 50"), std::string::npos);  // the deck, echoed
  EXPECT_NE(s.find("\"mode\": \"static\""), std::string::npos);  // with defaults filled
}

TEST(Run, ImaginarySoundSpeedStopsLoudlyAndKeepsTheLastSnapshot) {
  // Without the low-density correction, the pellet particles next to a 12.5 um flyer at
  // 3.3 km/s expand to mu ~ 0.6 within 0.011 us, where unreacted JWL has c^2 < 0
  // (Appendix A.1): the run must stop there and say so.
  const std::string dir = test::fresh_dir("failure");
  const auto out = test::run_deck(
      test::kInertDeck,
      {"flyer.thickness_um=12.5", "flyer.velocity_km_s=3.3", "eos.low_density=none",
       "pellet.length_mm=0.1", "gauges.positions_mm=[0.02]", "time.end_us=0.05"},
      dir);
  EXPECT_NE(out.exit_code, 0);
  EXPECT_NE(out.exit.find("imaginary sound speed"), std::string::npos) << out.exit;
  EXPECT_NE(out.exit.find("particle"), std::string::npos) << out.exit;
  EXPECT_NE(out.exit.find("rho ="), std::string::npos) << out.exit;
  EXPECT_NE(out.exit.find("at step"), std::string::npos) << out.exit;
  EXPECT_NE(out.exit.find("sph.work_split"), std::string::npos) << out.exit;  // the remedy for a release
  const std::string s = test::read_file(dir + "/summary.json");
  EXPECT_NE(s.find("imaginary sound speed"), std::string::npos);
  // The initial snapshot and the failing state's snapshot, both in the series.
  EXPECT_TRUE(fs::exists(dir + "/snapshots/0001.h5"));
  EXPECT_NE(test::read_file(dir + "/snapshots/series.xmf").find("0001.h5"), std::string::npos);
  EXPECT_NE(test::read_file(dir + "/log.txt").find("FAILED"), std::string::npos);
}

TEST(Run, TimeStepCollapseStopsTheRun) {
  // Behind the shock the sound speed rises, so the step falls below 0.99 of the first. (With
  // the static alpha = 1, beta = 4 alpha of the default the impact's approach speed sets the
  // first step, the smallest: the report's VAD keeps the premise.)
  const std::string dir = test::fresh_dir("collapse");
  const auto out = test::run_deck(test::kInertDeck,
                                     {"resolution.d_over_dx=10", "time.min_dt_ratio=0.99",
                                      "dissipation.mode=variable", "dissipation.beta_ratio=2"},
                                     dir);
  EXPECT_NE(out.exit_code, 0);
  EXPECT_NE(out.exit.find("time step collapse"), std::string::npos) << out.exit;
  EXPECT_TRUE(fs::exists(dir + "/snapshots/0001.h5"));
}

// A static alpha above 1 shortens the step (pair::signal_speed): the linear viscosity is a
// diffusion, and at the CFL number 0.3 with the sound speed alone alpha = 1.5 put the 0.2 mm
// peak under the step-converged one, by 0.9 % at h = 1.5 dx (5.548 against 5.597 GPa) and
// 3 % at 2 dx (5.231 against 5.390). With the step scaled by alpha the default CFL number's
// peaks are within 0.3 % of those at half of it (measured 0.07 %).
TEST(Run, ViscousStepKeepsAStrongViscosityConverged) {
  const std::vector<std::string> sets = {"resolution.d_over_dx=40", "time.end_us=0.15",
                                         "output.snapshots=false", "dissipation.alpha=1.5"};
  auto half = sets;
  half.push_back("sph.cfl=0.15");
  const std::string a = test::fresh_dir("viscous_step_half"), b = test::fresh_dir("viscous_step");
  ASSERT_EQ(test::run_deck(test::kInertDeck, half, a).exit_code, 0);
  ASSERT_EQ(test::run_deck(test::kInertDeck, sets, b).exit_code, 0);
  const auto ref = diagnostics::read_run_gauges(a), run = diagnostics::read_run_gauges(b);
  for (std::size_t g = 0; g < ref.names.size(); ++g) {
    const double p_ref = *std::max_element(ref.P[g].begin(), ref.P[g].end());
    const double p_run = *std::max_element(run.P[g].begin(), run.P[g].end());
    EXPECT_NEAR(p_run, p_ref, 0.003 * p_ref) << ref.names[g];
  }
}

TEST(Run, InterfaceOpensUnderTensionUnlessBonded) {
  // Kapton's shock impedance (1.414 x 4.33) is below HNS-IV's (1.6 x 4.06): the flyer
  // rebounds. A contact that carries no tension lets it go: the gap grows past the kernel's
  // reach 2h (3 dx, 4 dx at the 1D default) and the flyer's momentum is then constant. Bonded,
  // the pellet holds it.
  const double dx = 0.05 / 20;
  auto contact_at = [&](const std::string& mode, const char* snap) {
    const std::string dir = test::fresh_dir("contact_" + mode);
    const auto out = test::run_deck(test::kInertDeck,
                                       {"resolution.d_over_dx=20", "time.end_us=0.3",
                                        "sph.contact=" + mode, "gauges.positions_mm=[0.02]"},
                                       dir);
    EXPECT_EQ(out.exit_code, 0) << out.exit;
    return read_contact(dir + "/snapshots/" + snap);
  };
  const Contact free_mid = contact_at("no_tension", "0004.h5");  // t = 0.2 us
  const Contact free_end = contact_at("no_tension", "0006.h5");  // t = 0.3 us
  EXPECT_GT(free_mid.pellet_front - free_mid.flyer_front, 3.0 * dx);
  EXPECT_GT(free_end.pellet_front - free_end.flyer_front,
            free_mid.pellet_front - free_mid.flyer_front);
  EXPECT_LT(free_end.flyer_momentum, 0.0);  // it rebounded
  // Free flight: only the flyer's own ringing, whose net force is zero, acts on it.
  EXPECT_NEAR(free_end.flyer_momentum, free_mid.flyer_momentum,
              1e-6 * std::abs(free_mid.flyer_momentum));
  // Bonded, the two stay a stretched lattice spacing apart (1.66 dx measured with h = 2 dx;
  // 1.5 dx was the bound at h = 1.5 dx), far below the free contact's 3 dx.
  const Contact bonded = contact_at("bonded", "0006.h5");
  EXPECT_LT(bonded.pellet_front - bonded.flyer_front, 2.0 * dx);
}

TEST(Run, GaugeFramesAgreeOnArrivalAheadOfAnyMotion) {
  // Material ahead of the shock is at rest, so a gauge that follows it and one fixed in
  // space at the same depth see the shock's foot arrive at the same time. At 0.5 GPa the
  // material has moved by about u dt ~ 0.08 mm/us x 1 ns < 0.1 um: 0.02 ns of shock travel;
  // the bound is 0.05 ns. (At 3 GPa they already differ by 0.1 ns.)
  auto arrival = [](const std::string& frame) {
    const std::string dir = test::fresh_dir("frame_" + frame);
    const auto out = test::run_deck(test::kInertDeck,
                                       {"resolution.d_over_dx=20", "time.end_us=0.06",
                                        "gauges.frame=" + frame, "gauges.positions_mm=[0.1]",
                                        "output.snapshots=false"},
                                       dir);
    EXPECT_EQ(out.exit_code, 0) << out.exit;
    const auto table = diagnostics::read_gauges_csv(dir + "/gauges.csv");
    return diagnostics::arrival_time(table.t, table.P[0], 0.5);
  };
  const double moving = arrival("material"), fixed = arrival("space");
  EXPECT_GT(moving, 0.02);
  EXPECT_NEAR(moving, fixed, 5e-5);
}

// A gauge keeps the largest pressure it read between two samples: a spike that lasts one
// step between samples is in gauges_max.csv, not in the samples.
TEST(Gauges, TheMaximumSinceTheLastSampleSeesASpikeTheSamplesMiss) {
  sph::ParticleSet<1> p;
  p.resize(5);
  p.n_real = 5;
  for (std::size_t a = 0; a < 5; ++a) {
    p.x[a][0] = 0.1 * (static_cast<double>(a) - 2.0);
    p.h[a] = 0.1;
    p.m[a] = 0.1;
    p.rho[a] = 1.0;
    p.material[a] = 1;
  }
  diagnostics::Gauges g({0.0}, 1.0, false, 1);  // one gauge at 0, a sample every 1 us
  auto at = [&](double P, double t) {
    for (auto& x : p.P) x = P;
    g.sample(p, t);
  };
  at(1.0, 0.0);
  at(1.0, 0.4);
  at(9.0, 0.5);  // the spike, between the samples at 0 and 1
  at(1.0, 0.6);
  at(2.0, 1.0);
  at(2.0, 1.7);
  at(3.0, 2.0);
  ASSERT_EQ(g.times().size(), 3u);
  EXPECT_DOUBLE_EQ(g.pressures()[0][1], 2.0);        // the sample at 1 us: no spike in it
  EXPECT_DOUBLE_EQ(g.pressure_maxima()[0][0], 1.0);  // t = 0
  EXPECT_DOUBLE_EQ(g.pressure_maxima()[0][1], 9.0);  // (0, 1]: the spike
  EXPECT_DOUBLE_EQ(g.pressure_maxima()[0][2], 3.0);  // (1, 2]: its end sample
  const std::string csv = g.csv(diagnostics::Gauges::Table::pressure_max);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t_us,P_0mm");
}

// Regularised onto the initial lattice every 50 steps (section 6.1.1's mode b), the 1D
// impact keeps its gauges: peaks within 3 % and arrivals within 0.5 ns of the standard run
// (measured: 2.2 % and 0.2 ns at d/dx = 20, 0.9 % and 0.1 ns with stop 27's alpha = 1,
// h = 2 dx: the wider front carries more of the remap's smoothing), and its total energy
// to round-off.
// Run `test`'s gauges against run `ref`'s: each peak within `peak` of the reference's (or of
// `floor` GPa where that is larger), each arrival at 1 GPa within `arrival` us.
void expect_same_gauges(const std::string& test, const std::string& ref_dir, double peak, double floor,
                        double arrival) {
  const auto ref = diagnostics::read_run_gauges(ref_dir), reg = diagnostics::read_run_gauges(test);
  ASSERT_EQ(ref.names.size(), reg.names.size());
  for (std::size_t g = 0; g < ref.names.size(); ++g) {
    const double p_ref = *std::max_element(ref.P[g].begin(), ref.P[g].end());
    const double p_reg = *std::max_element(reg.P[g].begin(), reg.P[g].end());
    EXPECT_NEAR(p_reg, p_ref, peak * std::max(p_ref, floor)) << ref.names[g];
    EXPECT_NEAR(diagnostics::arrival_time(reg.t, reg.P[g], 1.0), diagnostics::arrival_time(ref.t, ref.P[g], 1.0),
                arrival)
        << ref.names[g];
  }
}

// Mode e (resolution.mode = ahead): fine (d/dx = 40) in the band around the flyer and the
// shock, coarse (d/dx = 5) elsewhere, refining only pristine material ahead of the shock.
// No shocked particle is remapped, so the gauges are the fine uniform run's to what the
// coarse particles beyond the band can change: nothing reaches them before they are
// refined. Measured: peaks within 0.02 %, arrivals equal at the 0.05 ns sampling; allowed
// 0.5 % and 0.1 ns. Fewer particle-steps (measured 0.86 of the uniform run's at this short
// time, the band a large part of the 1.5 mm pellet; 0.36 at d/dx = 80 to 0.3 us; allowed
// 0.9), total energy to round-off.
TEST(Run, AheadZoningKeepsTheGaugesOfTheFineRun) {
  const std::vector<std::string> sets = {"resolution.d_over_dx=40", "time.end_us=0.15", "output.snapshots=false",
                                         "resolution.mode=standard"};
  auto ahead = sets;
  ahead.back() = "resolution.mode=ahead";
  const std::string a = test::fresh_dir("ahead_ref"), b = test::fresh_dir("ahead");
  ASSERT_EQ(test::run_deck(test::kInertDeck, sets, a).exit_code, 0);
  const auto out = test::run_deck(test::kInertDeck, ahead, b);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const std::string log = test::read_file(b + "/log.txt");
  EXPECT_NE(log.find("regularised at step 50"), std::string::npos);
  // Each regularisation after the first is priced in plain steps (issue 12, item 12).
  EXPECT_NE(log.find(" steps of ", log.find("regularised at step 50")), std::string::npos);
  expect_same_gauges(b, a, 0.005, 1.0, 0.1e-3);
  const std::string sa = test::read_file(a + "/summary.json"), sb = test::read_file(b + "/summary.json");
  EXPECT_LT(json_number(sb, "energy"), 1e-11);
  EXPECT_LT(json_number(sb, "particle_steps"), 0.9 * json_number(sa, "particle_steps"));
}

TEST(Run, RegularisedImpactKeepsItsGaugesAndEnergy) {
  const std::vector<std::string> sets = {"resolution.d_over_dx=20", "time.end_us=0.15",
                                         "output.snapshots=false", "resolution.mode=standard"};
  auto regularised = sets;
  regularised.back() = "resolution.mode=uniform";
  regularised.push_back("resolution.regularise_every=50");
  const std::string a = test::fresh_dir("regularised_ref"), b = test::fresh_dir("regularised");
  ASSERT_EQ(test::run_deck(test::kInertDeck, sets, a).exit_code, 0);
  const auto out = test::run_deck(test::kInertDeck, regularised, b);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const std::string log = test::read_file(b + "/log.txt");
  EXPECT_NE(log.find("regularised at step 50"), std::string::npos);
  EXPECT_NE(log.find(" steps of ", log.find("regularised at step 50")), std::string::npos);
  expect_same_gauges(b, a, 0.03, 0.0, 0.5e-3);
  EXPECT_LT(json_number(test::read_file(b + "/summary.json"), "energy"), 1e-11);
}
