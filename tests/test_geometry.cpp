#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "swarmform/geometry.hpp"
#include "swarmform/rng.hpp"

using namespace swarmform;

TEST(Geometry, PairSpacingMatchesBruteForce) {
  Rng rng(41);
  for (int trial = 0; trial < 50; ++trial) {
    Points points;
    const int n = 2 + static_cast<int>(rng.below(60));
    for (int i = 0; i < n; ++i) {  // some on a lattice, for equal x and equal distances
      if (rng.uniform01() < 0.3)
        points.push_back(
            Vec2(static_cast<double>(rng.below(5)), static_cast<double>(rng.below(5))));
      else
        points.push_back(Vec2(rng.uniform(0, 6), rng.uniform(0, 6)));
    }
    const double contact = rng.uniform(0, 2);
    double least = std::numeric_limits<double>::infinity();
    std::size_t closer = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
      for (std::size_t j = i + 1; j < points.size(); ++j) {
        const double d = (points[i] - points[j]).norm();
        least = std::min(least, d);
        closer += d < contact;
      }
    const PairSpacing got = pair_spacing(points, contact);
    EXPECT_EQ(got.least, least) << trial;
    EXPECT_EQ(got.closer, closer) << trial;
    EXPECT_EQ(min_pairwise_distance(points), least) << trial;
  }
}
