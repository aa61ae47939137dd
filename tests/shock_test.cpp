// The inert 1D impact against the shock states of the two Hugoniots (independent of SPH).
#include <gtest/gtest.h>

#include <numeric>

#include "src/materials/eos.hpp"
#include "src/materials/hugoniot.hpp"
#include "tests/test_support.hpp"

using namespace ignis;

namespace {

// Impedance match of standard-form Kapton at 2.2 km/s onto HNS-IV at rest at P = 0.
materials::ImpactState expected_impact() {
  const auto kapton = materials::kapton(materials::EnergyForm::standard);
  const auto hns = materials::hns4(materials::EnergyForm::standard,
                                   materials::LowDensityCorrection::power);
  const double e0 = materials::energy_at_pressure(hns.unreacted, 1.6, 0.0);
  auto P_k = [&](double rho, double e) { return materials::state(kapton, rho, e).P; };
  auto P_h = [&](double rho, double e) { return materials::mixture_pressure(hns, rho, e, 0.0); };
  return materials::impedance_match(P_k, kapton.rho0, 0.0, P_h, 1.6, e0, 2.2);
}

class InertImpact : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::fresh_dir("shock_test");
    const auto outcome = test::run_deck(
        test::kInertDeck,
        {"resolution.d_over_dx=80", "time.end_us=0.045", "gauges.interval_ns=0.1",
         "gauges.positions_mm=[0.02, 0.04, 0.12]", "output.snapshots=false"},
        dir_);
    ASSERT_EQ(outcome.exit_code, 0) << outcome.exit;
    table_ = diagnostics::read_gauges_csv(dir_ + "/gauges.csv");
  }
  static std::string dir_;
  static diagnostics::GaugeTable table_;
};
std::string InertImpact::dir_;
diagnostics::GaugeTable InertImpact::table_;

}  // namespace

TEST_F(InertImpact, PlateauPressureMatchesImpedanceMatch) {
  const auto match = expected_impact();
  ASSERT_NEAR(match.target.P, match.flyer.P, 1e-9);
  // The plateau at the 0.02 mm gauge lasts from the shock's arrival (~5 ns) until the
  // release from the flyer's free rear surface arrives (~20 ns). Averaged from 4 ns after
  // arrival (past the shock's rise, ~3h/Us) to 18 ns. The 2 % bound is the issue's; at
  // d/dx = 80 the mean is +0.17 %.
  const auto& t = table_.t;
  const auto& P = table_.P[0];
  const double arrival = diagnostics::arrival_time(t, P, 0.5 * match.target.P);
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] > arrival + 0.004 && t[k] < 0.018) sum += P[k], ++n;
  ASSERT_GT(n, 20);
  EXPECT_NEAR(sum / n, match.target.P, 0.02 * match.target.P)
      << "impedance match: P = " << match.target.P << " GPa";
}

TEST_F(InertImpact, ShockSpeedMatchesTheHugoniot) {
  const auto match = expected_impact();
  // The gauges follow the material, so the time between the shock's arrivals at initial
  // depths 0.04 and 0.12 mm is their distance over Us, the speed relative to the material
  // ahead. Arrival is timed at half the plateau pressure, the same point on a steady
  // profile at both gauges; the release from the flyer's rear catches the front only
  // beyond 0.15 mm (measured), so the front is steady in between. Measured: 4.0556 against
  // 4.0576 mm/us. From 0.02 mm it is 0.8 % slower: the front is still forming there, 32 h
  // from the impact, and a coarser run forms it later still (d/dx = 40: 4.5 %). 1 % is
  // asserted: the front's steady width, about 2 ns here, changing by 10 % between the
  // gauges would move the arrival by 0.2 ns of the 20 ns.
  const double Ptr = 0.5 * match.target.P;
  const double t1 = diagnostics::arrival_time(table_.t, table_.P[1], Ptr);
  const double t2 = diagnostics::arrival_time(table_.t, table_.P[2], Ptr);
  ASSERT_GT(t1, 0);
  ASSERT_GT(t2, t1);
  EXPECT_NEAR(0.08 / (t2 - t1), match.target.Us, 0.01 * match.target.Us)
      << "Hugoniot Us = " << match.target.Us << " mm/us";
}

// The snapshots' velocity divergence (the continuity equation's, -d ln rho / dt, where no
// Cullen-Dehnen switch keeps its own) obeys the divergence theorem: over the pellet's
// particles of initial depth 0.03-0.25 mm, which hold the shock at 30 ns (about 0.12 mm
// deep), the sum of V_a div v_a is the velocity jump between the window's ends, v(0.25) -
// v(0.03), measured from the snapshot's velocities alone. 3 % of the jump: the ends'
// kernels reach 2 h past them into smooth flow (the lattice moment, 0.996 at h = 2 dx, is
// divided out by sph.moment_correction). Ahead of the shock the material is at rest (div v = 0).
TEST(InertImpactSnapshot, VelocityDivergenceIsTheContinuityEquations) {
  const std::string dir = test::fresh_dir("shock_test_div_v");
  const auto outcome = test::run_deck(test::kInertDeck,
                                      {"resolution.d_over_dx=20", "time.end_us=0.03",
                                       "output.snapshot_interval_us=0.03", "resolution.mode=standard"},
                                      dir);
  ASSERT_EQ(outcome.exit_code, 0) << outcome.exit;
  const std::string snap = dir + "/snapshots/0001.h5";
  const auto div_v = test::read_dataset(snap, "velocity_divergence");
  const auto v = test::read_dataset(snap, "velocity");
  const auto x0 = test::read_dataset(snap, "initial_position");
  const auto m = test::read_dataset(snap, "mass");
  const auto rho = test::read_dataset(snap, "density");
  const auto material = test::read_dataset(snap, "material");
  double sum = 0, v_left = 0, v_right = 0, left = 1e9, right = -1e9, ahead = 0;
  for (std::size_t a = 0; a < div_v.size(); ++a) {
    const double depth = x0[3 * a];
    if (material[a] != 1 || depth < 0.03 || depth > 0.25) continue;
    sum += m[a] / rho[a] * div_v[a];
    if (depth < left) left = depth, v_left = v[3 * a];
    if (depth > right) right = depth, v_right = v[3 * a];
    if (depth > 0.2) ahead = std::max(ahead, std::abs(div_v[a]));
  }
  const double jump = v_right - v_left;
  ASSERT_LT(jump, -0.3) << "the window should hold the shock (particle velocity ~0.7 km/s)";
  EXPECT_NEAR(sum, jump, 0.03 * std::abs(jump));
  EXPECT_LT(ahead, 1e-9);
}
