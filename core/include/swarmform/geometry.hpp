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

// How many pairs of the set lie closer than `distance` (robots in contact: 2 r).
std::size_t pairs_closer_than(const Points& points, double distance);

}  // namespace swarmform
