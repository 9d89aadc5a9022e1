#include <gtest/gtest.h>

#include <vector>

#include "swarmform/rng.hpp"

using swarmform::Rng;

// Pinned outputs: starts derive from raw bits, so every compiler and library must give these.
TEST(Rng, FixedOutputsForAFixedSeed) {
  Rng r(42);
  EXPECT_EQ(r.next(), 1546998764402558742ULL);
  EXPECT_EQ(r.next(), 6990951692964543102ULL);
  EXPECT_EQ(r.next(), 12544586762248559009ULL);
  Rng q(42);
  EXPECT_DOUBLE_EQ(q.uniform01(), 1546998764402558742ULL / 2048 * 0x1.0p-53);
}

TEST(Rng, UniformAndBoundedLookUniform) {
  Rng r(1);
  std::vector<int> bins(10, 0);
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ++bins[static_cast<int>(u * 10)];
  }
  double chi2 = 0;
  for (int b : bins) chi2 += (b - n / 10.0) * (b - n / 10.0) / (n / 10.0);
  EXPECT_LT(chi2, 27.9);  // 99.9th percentile of chi-square with 9 degrees of freedom
  std::vector<int> hits(7, 0);
  for (int i = 0; i < 7000; ++i) ++hits[r.below(7)];
  for (int h : hits) EXPECT_GT(h, 800);
}
