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

double min_pairwise_distance(const Points& points) {
  // Sort by x and sweep: each point is compared only with those within the best distance in x.
  std::vector<Vec2> sorted(points);
  std::sort(sorted.begin(), sorted.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    for (std::size_t j = i + 1; j < sorted.size(); ++j) {
      if (sorted[j].x() - sorted[i].x() >= best) break;
      best = std::min(best, (sorted[j] - sorted[i]).norm());
    }
  }
  return best;
}

std::size_t pairs_closer_than(const Points& points, double distance) {
  std::vector<Vec2> sorted(points);
  std::sort(sorted.begin(), sorted.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x(); });
  std::size_t count = 0;
  for (std::size_t i = 0; i < sorted.size(); ++i)
    for (std::size_t j = i + 1; j < sorted.size() && sorted[j].x() - sorted[i].x() < distance; ++j)
      count += (sorted[j] - sorted[i]).squaredNorm() < distance * distance;
  return count;
}

}  // namespace swarmform
