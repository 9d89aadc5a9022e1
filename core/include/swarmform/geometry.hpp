// Plane geometry shared by every module: points, disks and boxes.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace swarmform {

using Vec2 = Eigen::Vector2d;
using Points = std::vector<Vec2>;

struct Disk {
  Vec2 center{0, 0};
  double radius = 0;
};

struct Box {
  Vec2 min{0, 0};
  Vec2 max{0, 0};
  Vec2 size() const { return max - min; }
};

// Smallest axis-aligned box holding every point (points must not be empty).
Box bounding_box(const Points& points);

// Least distance between two distinct points of the set (infinity for fewer than two).
double min_pairwise_distance(const Points& points);

// The least distance, and how many pairs lie closer than `contact` (robots touching: 2 r), in
// one sweep.
struct PairSpacing {
  double least;
  std::size_t closer;
};
PairSpacing pair_spacing(const Points& points, double contact);

}  // namespace swarmform
