#include "swarmform/geometry.hpp"

#include <algorithm>
#include <limits>

namespace swarmform {

Box bounding_box(const Points& points) {
  Box box{points.front(), points.front()};
  for (const Vec2& p : points) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

PairSpacing pair_spacing(const Points& points, double contact) {
  // Sort by x and sweep: each point is compared only with those within the best distance (or
  // the contact distance) in x.
  std::vector<Vec2> sorted(points);
  std::sort(sorted.begin(), sorted.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  PairSpacing out{std::numeric_limits<double>::infinity(), 0};
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    for (std::size_t j = i + 1; j < sorted.size(); ++j) {
      if (sorted[j].x() - sorted[i].x() >= std::max(out.least, contact)) break;
      const double d = (sorted[j] - sorted[i]).norm();
      out.least = std::min(out.least, d);
      out.closer += d < contact;
    }
  }
  return out;
}

double min_pairwise_distance(const Points& points) { return pair_spacing(points, 0).least; }

}  // namespace swarmform
