// The dimensions a typed test runs in: TYPED_TEST_SUITE(Suite, ignis::test::AllDimensions),
// and TypeParam::D in its body.
#pragma once
#include <gtest/gtest.h>

namespace ignis::test {

template <int Dim>
struct Dimension {
  static constexpr int D = Dim;
};
using AllDimensions = ::testing::Types<Dimension<1>, Dimension<2>, Dimension<3>>;

}  // namespace ignis::test
