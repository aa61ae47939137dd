// The grid's tags on a synthetic 1D state with every band in it: a shock (a tanh velocity
// ramp, its div v known in closed form), a burn band, fully burnt material behind, and
// material at rest ahead; leaves of the right bands are refined, quiet ones coarsened, and
// no leaf is refined below 2 h of its particles.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/points.hpp"
#include "coupling/tags.hpp"

using namespace ignis;

namespace {

struct Synthetic {
  sph::ParticleSet<1> p;
  std::vector<double> div_v;
};

// On [0, 8] at spacing 1e-3, h = 2e-3, c = 2: the shock at x_s = 5 (the velocity falls from
// 1 to 0 over a width w = 3 h: div v = -(1 / 2w) sech^2((x - x_s) / w)); F = 1 below 2,
// F = 0.5 on [3.5, 3.55), P = 5 behind the shock and 0 ahead. The quiet ends are farther
// from the bands than the 2:1 grading from the finest leaves to the coarsest needs (~1).
Synthetic synthetic_state() {
  Synthetic s;
  auto& p = s.p;
  const std::size_t n = 8000;
  const double dx = 1e-3, h = 2e-3, w = 3 * h, xs = 5.0;
  p.resize(n);
  p.F.assign(n, 0.0);
  p.n_real = n;
  s.div_v.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    const double x = (static_cast<double>(a) + 0.5) * dx;
    p.x[a][0] = x;
    p.h[a] = h;
    p.c[a] = 2.0;
    p.v[a][0] = 0.5 * (1 - std::tanh((x - xs) / w));
    const double sech = 1.0 / std::cosh((x - xs) / w);
    s.div_v[a] = -0.5 / w * sech * sech;
    p.P[a] = x < xs ? 5.0 : 0.0;
    p.F[a] = x < 2.0 ? 1.0 : (x >= 3.5 && x < 3.55 ? 0.5 : 0.0);
  }
  return s;
}

TEST(Tags, BandsAreRefinedAndQuietMaterialCoarsened) {
  const Synthetic s = synthetic_state();
  grid::Forest<1> f({0.0}, 8.0, {1}, 3, 12);  // leaves of 1 at the coarsest
  coupling::TagSettings set;
  set.lead = 0.05;
  // Refine to the finest level the particles allow, adapting as a regulariser would.
  coupling::TagReport r;
  for (int round = 0; round < 12; ++round) {
    const auto tags = coupling::leaf_tags<1>(f, grid::bin_points<1>(f, coupling::points_of<1>(s.p)), s.p, s.div_v, set, &r);
    f.adapt(tags);
  }
  // -h div v / c > 0.05 where sech^2 > 0.6: |x - x_s| < 0.66 w; the foremost shocked
  // particle is the last one inside that.
  EXPECT_NEAR(r.shock_front, 5.0 + 0.66 * 6e-3, 1.5e-3);
  EXPECT_EQ(r.burning, 50u);  // [3.5, 3.55) at 1e-3
  auto level_at = [&f](double x) { return f.leaf(f.locate({x})).level; };
  // 8 / 2^10 = 7.8e-3 has halves of 3.9e-3 < 2 h = 4e-3: level 10 is the finest the
  // particles allow, below the forest's 12.
  EXPECT_EQ(level_at(5.0), 10);    // the shock
  EXPECT_EQ(level_at(5.045), 10);  // the lead band, 0.05 ahead
  EXPECT_EQ(level_at(3.52), 10);   // burning
  EXPECT_EQ(level_at(1.5), 3);     // fully burnt: quiet, back at the coarsest
  EXPECT_EQ(level_at(7.5), 3);     // at rest ahead of the lead band
  // Between the bands, shocked but unburnt material (P = 5) is not quiet and has no band
  // of its own: coarser than the bands.
  EXPECT_LT(level_at(4.3), 10);
  for (const auto& face : f.faces())
    EXPECT_LE(std::abs(f.leaf(face.low).level - f.leaf(face.high).level), 1);
}

}  // namespace
