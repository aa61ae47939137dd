// The SPH of particles/ in 2D and 3D against exact ideal-gas solutions: Sod's shock tube
// (exact Riemann solution) and the Sedov-Taylor blast (similarity solution), with the
// smoothing length following the density (standard SPH).
#include <gtest/gtest.h>

#include <cstdio>
#include <algorithm>
#include <map>

#include "src/verification/gas_problems.hpp"
#include "tests/test_support.hpp"

namespace {

using namespace ignis;
using namespace ignis::verification;

// The mean of a field over the particles with lo < x < hi.
template <int D, class F>
double mean_over(const GasRun<D>& r, double lo, double hi, F field) {
  double sum = 0;
  int n = 0;
  for (std::size_t a = 0; a < r.p().n_real; ++a)
    if (r.p().x[a][0] > lo && r.p().x[a][0] < hi) {
      sum += field(a);
      ++n;
    }
  return sum / n;
}

// The plateau between contact (x = u* t = 0.185) and shock (0.350) at t = 0.2: exact
// p* = 0.30313, u* = 0.92745 (Toro). Its interior [0.21, 0.31] is 3.3 h from either
// discontinuity at dx = 0.01, where 2 % allows the post-shock ringing the switches leave;
// at dx = 0.02 it is 1.7 h from them and the plateau is not resolved (the 1D and 2D runs
// at that spacing are 3-5 % low as well): 6 %.
template <int D>
void expect_star_plateau(const GasRun<D>& r, double tolerance) {
  const StarState star = star_state(sod_problem());
  const double P = mean_over(r, 0.21, 0.31, [&](std::size_t a) { return r.p().P[a]; });
  const double u = mean_over(r, 0.21, 0.31, [&](std::size_t a) { return r.p().v[a][0]; });
  EXPECT_NEAR(P, star.P, tolerance * star.P);
  EXPECT_NEAR(u, star.u, tolerance * star.u);
}

// 2D, a periodic slab 12 particles across, dx = 0.01 (2,400 particles). L1 of density over
// |x| < 0.5 at t = 0.2 was 0.0126 when written (0.0194 at dx = 0.02, 0.0094 at 0.005: order
// 0.5, the contact's smearing, which grows as the square root of the dissipation's reach).
// The bound 0.016 leaves 25 % for other compilers' round-off; a scheme that smeared the
// shock or the contact over twice the width would exceed it.
TEST(Sod, TwoDimensionalTubeAgainstTheExactRiemannSolution) {
  auto coarse = make_sod<2>(0.02, 12, 1.0);
  coarse.sim.run_until(0.2);
  auto r = make_sod<2>(0.01, 12, 1.0);
  r.sim.run_until(0.2);
  const double l1 = sod_density_l1(r);
  std::printf("Sod 2D: %zu particles, L1 %.5f (dx = 0.02: %.5f)\n", r.p().n_real, l1,
              sod_density_l1(coarse));
  EXPECT_LT(l1, 0.016);
  EXPECT_LT(l1, 0.8 * sod_density_l1(coarse));  // converges
  expect_star_plateau(r, 0.02);
}

// 3D, a periodic slab 12 x 12 across, dx = 0.02 (14,400 particles): L1 was 0.0189 when
// written (2D at this spacing: 0.0194, 1D: 0.0221); bound 0.024 (25 %).
TEST(Sod, ThreeDimensionalTubeAgainstTheExactRiemannSolution) {
  auto r = make_sod<3>(0.02, 12, 1.0);
  r.sim.run_until(0.2);
  const double l1 = sod_density_l1(r);
  std::printf("Sod 3D: %zu particles, L1 %.5f\n", r.p().n_real, l1);
  EXPECT_LT(l1, 0.024);
  expect_star_plateau(r, 0.06);
}

// SPH-EXA's Sedov set-up at n = 30 (dx = 1/30), the octant with three symmetry planes
// (3,375 particles), to t = 0.05: R = xi0 (E t^2 / rho)^(1/5) = 0.3475. The SPH density peak
// sits behind the exact shock, where the kernel smears it (0.26 h behind, in bins of 0.2 h,
// when written): its radius must be within [R - h, R]. L1 over all particles was 0.112 when written (SPH-EXA reports 0.090
// at n = 50); bound 0.14. Energy is conserved with the mirrors to round-off.
TEST(Sedov, BlastAgainstTheSimilaritySolution) {
  auto r = make_sedov(30, true, 1.45, 1.1);
  double e0 = 0;
  for (std::size_t a = 0; a < r.p().n_real; ++a) e0 += r.p().m[a] * r.p().e[a];
  r.sim.run_until(0.05);
  const double R = shock_radius(sedov_problem(), 0.05);
  const int bins = 50;
  const auto profile = radial_density(r, bins, 0.5);
  const int peak = static_cast<int>(std::max_element(profile.begin(), profile.end()) - profile.begin());
  const double r_peak = (peak + 0.5) * 0.5 / bins, h = 1.45 / 30;
  const double l1 = sedov_density_l1(r);
  double e1 = 0;
  for (std::size_t a = 0; a < r.p().n_real; ++a)
    e1 += r.p().m[a] * (r.p().e[a] + 0.5 * r.p().v[a].squaredNorm());
  std::printf("Sedov: R = %.4f, SPH peak at %.4f (h = %.4f), peak rho %.3f, L1 %.4f, energy drift %.2e\n",
              R, r_peak, h, profile[peak], l1, e1 / e0 - 1);
  EXPECT_GT(r_peak, R - h);
  EXPECT_LT(r_peak, R);
  EXPECT_LT(l1, 0.14);
  EXPECT_NEAR(e1 / e0, 1.0, 1e-10);
}

// The octant with mirror planes against the full periodic box at n = 20: the mirror ghosts
// are the full box's particles, so the states agree up to the growth of round-off (2e-6
// relative in density, particle by particle, when written; a wrong image of velocity or
// position shows at the 1e-2 level) away from the octant's far faces, which are free where
// the box is periodic (the cold gas there stirs at the 1e-4 level).
TEST(Sedov, OctantWithSymmetryPlanesMatchesTheFullBox) {
  auto octant = make_sedov(20, true, 1.45, 1.1), full = make_sedov(20, false, 1.45, 1.1);
  auto key = [](const sph::Vec<3>& x) {
    return std::array<long, 3>{std::lround(x[0] * 40), std::lround(x[1] * 40), std::lround(x[2] * 40)};
  };
  std::map<std::array<long, 3>, std::uint32_t> id_of;  // full-box id by initial lattice cell
  for (std::size_t a = 0; a < full.p().n_real; ++a) id_of[key(full.p().x[a])] = full.p().id[a];
  std::vector<std::uint32_t> partner(octant.p().n_real);
  for (std::size_t a = 0; a < octant.p().n_real; ++a) partner[octant.p().id[a]] = id_of.at(key(octant.p().x[a]));
  for (auto* r : {&octant, &full}) {
    r->sim.run_until(0.03);
  }
  EXPECT_EQ(octant.sim.steps(), full.sim.steps());
  std::vector<double> rho_full(full.p().n_real);
  for (std::size_t a = 0; a < full.p().n_real; ++a) rho_full[full.p().id[a]] = full.p().rho[a];
  double worst = 0;
  for (std::size_t a = 0; a < octant.p().n_real; ++a)
    if (octant.p().x[a].maxCoeff() < 0.4)
      worst = std::max(worst, std::abs(octant.p().rho[a] / rho_full[partner[octant.p().id[a]]] - 1));
  EXPECT_LT(worst, 1e-5);
}

}  // namespace

namespace {

// Sod's tube as a scene from its deck (examples/verification/sod_1d.toml) at dx = 0.00125 (1600
// particles): the run directory's last snapshot against the exact Riemann solution, every
// plateau and both waves. The solution depends on t / dx alone (nothing else sets a length),
// so a coarse run is an early one: at dx = 0.01 (t / dx = 20) the left star region is still
// in its start-up transient (-2.5 % there); at t / dx = 160 it has settled (issue 10, bench/
// RESULTS.md). Measured: L1(rho) 0.0027; p* -0.64 % left, +0.90 % right; rho* -0.48 % left,
// +0.78 % right; the shock 0.0019 and the contact 0.0018 behind (1 - 2 h). With the
// report's kernel (sph.moment_correction = false) the left star state grew with t / dx
// (+0.34, +0.74, +0.85 % at dx = 0.00125, 0.000625, 0.0003125); with the lattice moment
// corrected it converges (-0.64, -0.24, -0.13 %), and the right one stays at +0.8-0.9 %.
// Bounds: each star state to 1 % (the issue's), L1 0.01, the positions to 0.005 (4 h of
// this run: the lag of a wave started from a sharp jump, which shrinks with dx - 0.0090,
// 0.0054, 0.0047, 0.0026 from dx = 0.01 to 0.00125, bench/sod_study.sh).
// The figures of a Sod run's snapshot at t = 0.2 against the exact solution.
struct SodFigures {
  double l1, p_left, p_right, rho_left, rho_right, shock, contact;  // and their exact values:
  double p_left_exact, p_right_exact, rho_left_exact, rho_right_exact, shock_exact, contact_exact;
};

SodFigures sod_figures(const std::string& snapshot) {
  const auto x = ignis::test::read_dataset(snapshot, "position"), rho = ignis::test::read_dataset(snapshot, "density");
  const auto P = ignis::test::read_dataset(snapshot, "pressure");
  const RiemannProblem sod = sod_problem();
  const double t = 0.2;
  const auto star_left = sample(sod, 0.5), star_right = sample(sod, 1.2);  // x/t in each
  double l1 = 0;
  int n = 0;
  std::vector<double> pl, pr, rl, rr;
  std::vector<std::pair<double, double>> profile;
  for (std::size_t a = 0; a < rho.size(); ++a) {
    const double xa = x[3 * a];
    profile.emplace_back(xa, rho[a]);
    if (std::abs(xa) >= 0.5) continue;
    l1 += std::abs(rho[a] - sample(sod, xa / t).rho);
    ++n;
    if (xa > 0.03 && xa < 0.14) pl.push_back(P[a]), rl.push_back(rho[a]);
    if (xa > 0.23 && xa < 0.31) pr.push_back(P[a]), rr.push_back(rho[a]);
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  std::sort(profile.begin(), profile.end());
  // The last x (from the left) where rho is above `level`, between `from` and `to`.
  auto crossing = [&](double level, double from, double to) {
    double at = from;
    for (const auto& [xa, r] : profile)
      if (xa > from && xa < to && r > level) at = xa;
    return at;
  };
  // The shock from the mass flux across it into gas at rest, the contact at u*.
  const double u_star = star_state(sod).u;
  return {l1 / n,
          median(pl),
          median(pr),
          median(rl),
          median(rr),
          crossing(0.5 * (star_right.rho + 0.125), 0.2, 0.5),
          crossing(0.5 * (star_left.rho + star_right.rho), 0.1, 0.3),
          star_left.P,
          star_right.P,
          star_left.rho,
          star_right.rho,
          star_right.rho * u_star / (star_right.rho - 0.125) * t,
          u_star * t};
}

// Each star state within 1 % of the exact one, the shock and the contact within 0.005.
void expect_star_states_and_waves(const SodFigures& f) {
  EXPECT_NEAR(f.p_left, f.p_left_exact, 0.01 * f.p_left_exact);
  EXPECT_NEAR(f.p_right, f.p_right_exact, 0.01 * f.p_right_exact);
  EXPECT_NEAR(f.rho_left, f.rho_left_exact, 0.01 * f.rho_left_exact);
  EXPECT_NEAR(f.rho_right, f.rho_right_exact, 0.01 * f.rho_right_exact);
  EXPECT_NEAR(f.shock, f.shock_exact, 0.005);
  EXPECT_NEAR(f.contact, f.contact_exact, 0.005);
}

// One line of a Sod run's figures: L1, the star states' and the waves' errors.
void print_sod(const char* what, const SodFigures& f) {
  std::printf("%s: L1 %.4f, p* %+.2f %% / %+.2f %%, rho* %+.2f %% / %+.2f %%, shock %+.4f, contact %+.4f\n", what,
              f.l1, 100 * (f.p_left / f.p_left_exact - 1), 100 * (f.p_right / f.p_right_exact - 1),
              100 * (f.rho_left / f.rho_left_exact - 1), 100 * (f.rho_right / f.rho_right_exact - 1),
              f.shock - f.shock_exact, f.contact - f.contact_exact);
}

// Runs examples/verification/<deck> at gas.dx = dx in a fresh directory `dir` and checks
// its last snapshot (t = 0.2): it ends ok, L1(rho) below 0.01, each star state within 1 % and
// the waves within 0.005 of the exact solution.
void expect_sod_deck_within_bounds(const std::string& deck, const std::string& dx, const std::string& dir) {
  const auto out = run_simulation(
      deck::Deck::load(std::string(IGNIS_SOURCE_DIR) + "/examples/verification/" + deck, {"gas.dx=" + dx}),
      dir, nullptr);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  const SodFigures f = sod_figures(dir + "/snapshots/0004.h5");
  print_sod((deck + " dx = " + dx).c_str(), f);
  EXPECT_LT(f.l1, 0.01);
  expect_star_states_and_waves(f);
}

TEST(SodScene, FromItsDeckAgainstTheExactSolution) {
  expect_sod_deck_within_bounds("sod_1d.toml", "0.00125", ignis::test::fresh_dir("sod_deck"));
}

// Sod's tube in 2D from its deck (examples/verification/sod_2d.toml) at dx = 0.0025 (16,000
// particles, the finest spacing of bench/sod_study.sh), where h follows the largest
// principal spacing (resolution.smoothing_length = auto: spacing in 2D gas scenes). The
// left star gas has expanded by 2.35 along x only: under the density rule its h fell to one
// spacing along x and the left star pressure came out +7.1 % (+5.4 % at dx = 0.005, +0.7 %
// at 0.01: it grew with t / dx, issue 10). Measured when written: L1(rho) 0.0036; p*
// -0.33 % left, +0.84 % right; rho* -0.28 % left, +0.89 % right (bench/RESULTS.md). Bounds
// as in 1D: each star state to 1 %, L1 0.01, the waves to 0.005.
TEST(SodScene, TwoDimensionalFromItsDeckBothStarStatesWithinOnePercent) {
  expect_sod_deck_within_bounds("sod_2d.toml", "0.0025", ignis::test::fresh_dir("sod_deck_2d"));
}

// Sod's 1D tube of FromItsDeckAgainstTheExactSolution regularised once, mid-run (mode uniform
// at step 800 of 1373: onto a uniform lattice of the left spacing, the right side's spacing
// ratio lost): each star state no further from the exact one than the unregularised run's
// plus 0.5 %, the waves within 0.005, L1 below 0.01 and within 1.3 times the unregularised
// run's. Measured: L1(rho) 0.0032 against 0.0027; p* -0.54 % / +1.07 % against -0.64 % /
// +0.90 %, rho* -0.40 % / +0.92 % against -0.48 % / +0.78 %: the remap adds up to 0.17 % to
// the right star state (0.45 % with the report's kernel, sph.moment_correction = false),
// whose particles now carry the left's spacing, 8 times less mass than they had.
TEST(SodScene, RegularisedMidRunStaysWithinItsUnregularisedErrorBound) {
  const std::string deck = std::string(IGNIS_SOURCE_DIR) + "/examples/verification/sod_1d.toml";
  const std::string a = ignis::test::fresh_dir("sod_plain"), b = ignis::test::fresh_dir("sod_regularised");
  ASSERT_EQ(run_simulation(deck::Deck::load(deck, {"gas.dx=0.00125"}), a, nullptr).exit_code, 0);
  const auto out = run_simulation(
      deck::Deck::load(deck, {"gas.dx=0.00125", "resolution.mode=uniform", "resolution.regularise_every=800"}), b,
      nullptr);
  ASSERT_EQ(out.exit_code, 0) << out.exit;
  ASSERT_NE(ignis::test::read_file(b + "/log.txt").find("regularised at step 800"), std::string::npos);
  const SodFigures f = sod_figures(a + "/snapshots/0004.h5"), g = sod_figures(b + "/snapshots/0004.h5");
  print_sod("Sod dx = 0.00125 plain", f);
  print_sod("Sod dx = 0.00125 regularised", g);
  EXPECT_LT(g.l1, 0.01);
  EXPECT_LT(g.l1, 1.3 * f.l1);
  auto within = [](double value, double plain, double exact) {
    return std::abs(value - exact) <= std::abs(plain - exact) + 0.005 * exact;
  };
  EXPECT_TRUE(within(g.p_left, f.p_left, f.p_left_exact)) << g.p_left << " against " << f.p_left;
  EXPECT_TRUE(within(g.p_right, f.p_right, f.p_right_exact)) << g.p_right << " against " << f.p_right;
  EXPECT_TRUE(within(g.rho_left, f.rho_left, f.rho_left_exact)) << g.rho_left << " against " << f.rho_left;
  EXPECT_TRUE(within(g.rho_right, f.rho_right, f.rho_right_exact)) << g.rho_right << " against " << f.rho_right;
  EXPECT_NEAR(g.shock, g.shock_exact, 0.005);
  EXPECT_NEAR(g.contact, g.contact_exact, 0.005);
}

}  // namespace
