// The forest of grid/ in 1D (ignis's dyadic trees), 2D (p4est) and 3D (p8est): counts and
// faces of a uniform brick against their closed forms, 2:1 balance after deep local
// refinement, point location, level bounds, and the adapt map that carries data.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "grid/forest.hpp"
#include "tests/dimensions.hpp"

using namespace ignis::grid;

namespace {

template <int D>
double volume(const Leaf<D>& l) {
  return std::pow(l.size, D);
}

template <int D>
bool holds(const Leaf<D>& l, const std::array<double, D>& x) {
  for (int k = 0; k < D; ++k)
    if (x[k] < l.lo[k] || x[k] > l.lo[k] + l.size) return false;
  return true;
}

// Refines toward `point` `times` times: each time the leaf holding it.
template <int D>
void refine_toward(Forest<D>& f, const std::array<double, D>& point, int times) {
  for (int r = 0; r < times; ++r) {
    std::vector<int> tags(f.size(), 0);
    tags[f.locate(point)] = 1;
    f.adapt(tags);
  }
}

template <class T>
class ForestTest : public ::testing::Test {};
TYPED_TEST_SUITE(ForestTest, ignis::test::AllDimensions);

// A brick of 3 x 2 x 1 trees at level L: 6 2^(L D) leaves; interior faces along axis k:
// (N_k - 1) prod_{j != k} N_j with N = trees 2^L per axis.
TYPED_TEST(ForestTest, UniformBrickHasItsLeavesAndFaces) {
  constexpr int D = TypeParam::D;
  std::array<double, D> lo{};
  std::array<int, D> trees{};
  const int per[3] = {3, 2, 1};
  for (int k = 0; k < D; ++k) trees[k] = per[k];
  const int L = 2;
  Forest<D> f(lo, 0.5, trees, L, 5);
  double leaves = 1, faces = 0;
  for (int k = 0; k < D; ++k) leaves *= trees[k] << L;
  for (int k = 0; k < D; ++k) faces += leaves / (trees[k] << L) * ((trees[k] << L) - 1);
  EXPECT_EQ(static_cast<double>(f.size()), leaves);
  EXPECT_EQ(static_cast<double>(f.faces().size()), faces);
  double total = 0;
  for (const auto& l : f.leaves()) total += volume<D>(l);
  double box = 1;
  for (int k = 0; k < D; ++k) box *= 0.5 * trees[k];
  EXPECT_NEAR(total, box, 1e-12 * box);
}

TYPED_TEST(ForestTest, DeepRefinementStaysBalancedAndLocatesPoints) {
  constexpr int D = TypeParam::D;
  std::array<double, D> lo{}, point{};
  std::array<int, D> trees{};
  for (int k = 0; k < D; ++k) {
    lo[k] = -1.0;
    trees[k] = 2;
    point[k] = -1.0 + 0.37 * (k + 1);  // inside, off every tree face
  }
  Forest<D> f(lo, 1.0, trees, 1, D == 3 ? 6 : 8);
  refine_toward<D>(f, point, 10);  // capped at max_level
  EXPECT_EQ(f.leaf(f.locate(point)).level, f.max_level());
  // 2:1 across every face, faces only between touching leaves, and every leaf's upper face
  // inside the brick covered by its face pairs exactly once (no pair missing or doubled,
  // hanging faces included).
  bool hanging = false;
  std::vector<double> covered(f.size(), 0.0);
  for (const auto& face : f.faces()) {
    const auto &a = f.leaf(face.low), &b = f.leaf(face.high);
    EXPECT_LE(std::abs(a.level - b.level), 1);
    EXPECT_NEAR(a.lo[face.axis] + a.size, b.lo[face.axis], 1e-12);
    hanging = hanging || a.level != b.level;
    covered[face.low] += std::pow(std::min(a.size, b.size), D - 1);
  }
  EXPECT_EQ(hanging, D > 1 || f.size() > 4u);
  for (std::size_t k = 0; k < f.size(); ++k) {
    const auto& l = f.leaf(k);
    double expected = 0;
    for (int axis = 0; axis < D; ++axis)
      if (l.lo[axis] + l.size < 1.0 - 1e-12) expected += std::pow(l.size, D - 1);
    EXPECT_NEAR(covered[k], expected, 1e-12) << "leaf " << k;
  }
  double total = 0;
  for (const auto& l : f.leaves()) total += volume<D>(l);
  EXPECT_NEAR(total, std::pow(2.0, D), 1e-12);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int s = 0; s < 200; ++s) {
    std::array<double, D> x;
    for (int k = 0; k < D; ++k) x[k] = u(rng);
    EXPECT_TRUE(holds<D>(f.leaf(f.locate(x)), x));
  }
  std::array<double, D> outside = point;
  outside[0] = 1.5;
  EXPECT_THROW(f.locate(outside), std::out_of_range);
}

// Data carried by the map keep their integral: a child takes its parent's value, a merged
// family the volume mean of its members. Coarsening everything returns to min_level, never
// below it.
TYPED_TEST(ForestTest, AdaptMapCarriesDataAndCoarseningStopsAtMinLevel) {
  constexpr int D = TypeParam::D;
  std::array<double, D> lo{}, point{};
  std::array<int, D> trees{};
  for (int k = 0; k < D; ++k) {
    trees[k] = 1;
    point[k] = 0.3;
  }
  Forest<D> f(lo, 1.0, trees, 1, 5);
  std::vector<double> value(f.size());
  for (std::size_t k = 0; k < f.size(); ++k) value[k] = 1.0 + static_cast<double>(k);
  auto integral = [&f](const std::vector<double>& v) {
    double s = 0;
    for (std::size_t k = 0; k < f.size(); ++k) s += v[k] * volume<D>(f.leaf(k));
    return s;
  };
  auto carry = [&f](const AdaptMap& map, const std::vector<double>& v, const std::vector<Leaf<D>>& old) {
    std::vector<double> out(map.first.size());
    for (std::size_t k = 0; k < out.size(); ++k) {
      double s = 0, w = 0;
      for (std::uint32_t j = map.first[k]; j < map.first[k] + map.count[k]; ++j) {
        s += v[j] * volume<D>(old[j]);
        w += volume<D>(old[j]);
      }
      out[k] = s / w;
    }
    (void)f;
    return out;
  };
  const double before = integral(value);
  for (int r = 0; r < 4; ++r) {
    std::vector<int> tags(f.size(), 0);
    tags[f.locate(point)] = 1;
    const auto old = f.leaves();
    value = carry(f.adapt(tags), value, old);
  }
  EXPECT_NEAR(integral(value), before, 1e-12 * before);
  for (int r = 0; r < 8; ++r) {
    const auto old = f.leaves();
    value = carry(f.adapt(std::vector<int>(f.size(), -1)), value, old);
  }
  EXPECT_EQ(f.size(), static_cast<std::size_t>(1) << D);  // min_level 1: 2^D leaves
  for (const auto& l : f.leaves()) EXPECT_EQ(l.level, 1);
  EXPECT_NEAR(integral(value), before, 1e-12 * before);
  EXPECT_THROW(f.adapt(std::vector<int>(3, 0)), std::invalid_argument);
}

}  // namespace

#include "grid/binning.hpp"

namespace {

// Every point lands in the leaf that holds it, each leaf's points are one range in leaf
// order, and binning the binned points again changes nothing.
TYPED_TEST(ForestTest, BinsArePointsInLeafOrder) {
  constexpr int D = TypeParam::D;
  std::array<double, D> lo{}, centre{};
  std::array<int, D> trees{};
  for (int k = 0; k < D; ++k) {
    trees[k] = 2;
    centre[k] = 0.8;
  }
  Forest<D> f(lo, 1.0, trees, 1, 5);
  refine_toward<D>(f, centre, 3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  std::vector<std::array<double, D>> x(2000);
  for (auto& p : x)
    for (int k = 0; k < D; ++k) p[k] = u(rng);
  const Bins b = bin_points<D>(f, x);
  ASSERT_EQ(b.start.back(), x.size());
  for (std::size_t k = 0; k < f.size(); ++k)
    for (std::uint32_t i = b.start[k]; i < b.start[k + 1]; ++i) {
      EXPECT_TRUE(holds<D>(f.leaf(k), x[b.order[i]]));
      EXPECT_EQ(b.leaf[b.order[i]], k);
    }
  std::vector<std::array<double, D>> sorted;
  for (std::uint32_t i : b.order) sorted.push_back(x[i]);
  const Bins again = bin_points<D>(f, sorted);
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(again.order[i], i);
}

}  // namespace
