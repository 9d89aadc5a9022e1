#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarmform/glyphs.hpp"

namespace swarmform {
namespace {

const std::string kChars = "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
const std::vector<int> kCounts = {1, 2, 3, 5, 10, 11, 32, 150, 600};

double stroke_length(char c) {
  double length = 0;
  for (const Polyline& line : glyph_strokes(c)) {
    for (std::size_t i = 1; i < line.size(); ++i) length += (line[i] - line[i - 1]).norm();
  }
  return length;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double u = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + u * ab)).norm();
}

double distance_to_strokes(const Vec2& p, char c) {
  double best = std::numeric_limits<double>::infinity();
  for (const Polyline& line : glyph_strokes(c)) {
    for (std::size_t i = 1; i < line.size(); ++i) {
      best = std::min(best, distance_to_segment(p, line[i - 1], line[i]));
    }
  }
  return best;
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Length over which two segments lie on top of each other (0 unless they are collinear).
double collinear_overlap(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  const double eps = 1e-9;
  const Vec2 d = a1 - a0;
  const double length = d.norm();
  const Vec2 dir = d / length;
  // Both ends of b must lie on a's line.
  if (std::abs(cross(dir, b0 - a0)) > eps || std::abs(cross(dir, b1 - a0)) > eps) return 0;
  const double s0 = dir.dot(b0 - a0);
  const double s1 = dir.dot(b1 - a0);
  const double lo = std::max(0.0, std::min(s0, s1));
  const double hi = std::min(length, std::max(s0, s1));
  return std::max(0.0, hi - lo);
}

TEST(Glyphs, EveryLetterAndDigitHasAGlyph) {
  for (char c : kChars) {
    EXPECT_TRUE(has_glyph(c)) << c;
    EXPECT_FALSE(glyph_strokes(c).empty()) << c;
    for (const Polyline& line : glyph_strokes(c)) EXPECT_GE(line.size(), 2u) << c;
  }
}

TEST(Glyphs, LowerCaseMapsToUpperCase) {
  for (char c = 'a'; c <= 'z'; ++c) {
    const char upper = static_cast<char>(c - 'a' + 'A');
    EXPECT_TRUE(has_glyph(c)) << c;
    EXPECT_EQ(&glyph_strokes(c), &glyph_strokes(upper)) << c;
    EXPECT_EQ(glyph_points(c, 17), glyph_points(upper, 17)) << c;
  }
}

TEST(Glyphs, UnknownCharactersHaveNoGlyph) {
  for (char c : std::string("# .-_!@\t\n") + '\0' + '\x7f' + '\xe9') {
    EXPECT_FALSE(has_glyph(c)) << static_cast<int>(c);
    EXPECT_THROW(glyph_strokes(c), std::invalid_argument) << static_cast<int>(c);
    EXPECT_THROW(glyph_points(c, 10), std::invalid_argument) << static_cast<int>(c);
  }
}

TEST(Glyphs, ErrorsNameTheCharacter) {
  try {
    glyph_points('#', 10);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'#'"), std::string::npos) << e.what();
  }
  try {
    glyph_points('Q', 0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'Q'"), std::string::npos) << e.what();
  }
}

TEST(Glyphs, CountBelowOneThrows) {
  EXPECT_THROW(glyph_points('A', 0), std::invalid_argument);
  EXPECT_THROW(glyph_points('A', -1), std::invalid_argument);
  EXPECT_THROW(glyph_points('7', std::numeric_limits<int>::min()), std::invalid_argument);
  EXPECT_THROW(glyph_points(' ', 0), std::invalid_argument);
}

TEST(Glyphs, StrokesLieInTheCell) {
  for (char c : kChars) {
    for (const Polyline& line : glyph_strokes(c)) {
      for (const Vec2& p : line) {
        EXPECT_TRUE(p.x() >= 0 && p.x() <= 4 && p.y() >= 0 && p.y() <= 6)
            << c << " (" << p.x() << ", " << p.y() << ")";
      }
    }
  }
}

TEST(Glyphs, NoSegmentHasZeroLength) {
  for (char c : kChars) {
    for (const Polyline& line : glyph_strokes(c)) {
      for (std::size_t i = 1; i < line.size(); ++i) {
        EXPECT_GT((line[i] - line[i - 1]).norm(), 1e-6) << c << " segment " << i;
      }
    }
  }
}

TEST(Glyphs, NoSegmentIsTracedTwice) {
  for (char c : kChars) {
    std::vector<std::pair<Vec2, Vec2>> segments;
    for (const Polyline& line : glyph_strokes(c)) {
      for (std::size_t i = 1; i < line.size(); ++i) segments.emplace_back(line[i - 1], line[i]);
    }
    for (std::size_t i = 0; i < segments.size(); ++i) {
      for (std::size_t j = i + 1; j < segments.size(); ++j) {
        const double overlap = collinear_overlap(segments[i].first, segments[i].second,
                                                 segments[j].first, segments[j].second);
        EXPECT_LE(overlap, 1e-9) << c << ": segments " << i << " and " << j << " overlap";
      }
    }
  }
}

TEST(Glyphs, ReturnsExactlyCountPoints) {
  for (char c : kChars) {
    for (int count : kCounts) EXPECT_EQ(glyph_points(c, count).size(), std::size_t(count)) << c;
  }
}

TEST(Glyphs, PointsLieOnStrokesInsideTheCell) {
  for (char c : kChars) {
    for (int count : kCounts) {
      for (const Vec2& p : glyph_points(c, count)) {
        EXPECT_LT(distance_to_strokes(p, c), 1e-9) << c << " count " << count;
        EXPECT_TRUE(p.x() >= 0 && p.x() <= 4 && p.y() >= 0 && p.y() <= 6)
            << c << " count " << count << " (" << p.x() << ", " << p.y() << ")";
      }
    }
  }
}

TEST(Glyphs, PointsAreDistinctAndWellSpaced) {
  for (char c : kChars) {
    const double length = stroke_length(c);
    for (int count : kCounts) {
      const Points points = glyph_points(c, count);
      const double d = min_pairwise_distance(points);
      if (count >= 2) {
        EXPECT_GT(d, 0) << c << " count " << count;
      }
      // Independent of how the sampler works: dots evenly spread along the strokes are at least
      // a good fraction of the mean arc spacing apart, even where strokes meet or cross.
      if (count >= 10) {
        EXPECT_GE(d, 0.3 * length / count) << c << " count " << count;
      }
    }
  }
}

TEST(Glyphs, SinglePointIsTheArcLengthMidpoint) {
  // L runs (0,6) -> (0,0) -> (4,0): length 10, so the midpoint is 5 down the stem.
  const Points points = glyph_points('L', 1);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].x(), 0, 1e-12);
  EXPECT_NEAR(points[0].y(), 1, 1e-12);
}

TEST(Glyphs, SpacingIsEvenByArcLength) {
  // On L (length 10) eleven points one unit apart, corner included, are the best sampling.
  const Points points = glyph_points('L', 11);
  ASSERT_EQ(points.size(), 11u);
  for (int k = 0; k <= 6; ++k) {
    EXPECT_NEAR(points[k].x(), 0, 1e-12) << k;
    EXPECT_NEAR(points[k].y(), 6 - k, 1e-12) << k;
  }
  for (int k = 7; k <= 10; ++k) {
    EXPECT_NEAR(points[k].x(), k - 6, 1e-12) << k;
    EXPECT_NEAR(points[k].y(), 0, 1e-12) << k;
  }
}

TEST(Glyphs, Deterministic) {
  for (char c : kChars) {
    for (int count : kCounts) {
      const Points a = glyph_points(c, count);
      const Points b = glyph_points(c, count);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(a[i].x()), std::bit_cast<std::uint64_t>(b[i].x()));
        EXPECT_EQ(std::bit_cast<std::uint64_t>(a[i].y()), std::bit_cast<std::uint64_t>(b[i].y()));
      }
    }
  }
}

}  // namespace
}  // namespace swarmform
