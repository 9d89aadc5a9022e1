// ORCA, written here rather than taken from RVO2: RVO2's programs allow one speed disk, while
// the paper's velocity set (22) is the lens of a speed disk and an acceleration disk, which
// changes every step of the linear programs. The half-plane construction follows the ORCA
// paper; the programs are the incremental 2-D LPs of that paper over the lens.
#include "swarmform/orca.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmform {

namespace {

constexpr double kEps = 1e-12;

double det(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Allowed velocities lie to the left of the directed line (det(direction, v - point) >= 0).
struct Line {
  Vec2 point{0, 0};
  Vec2 direction{1, 0};
};

// Parameter interval of the line inside a disk; false if the line misses it.
bool clip_to_disk(const Line& line, const Vec2& center, double radius, double* lo, double* hi) {
  const Vec2 rel = line.point - center;
  const double b = line.direction.dot(rel);
  const double disc = b * b - rel.squaredNorm() + radius * radius;
  if (disc < 0) return false;
  const double root = std::sqrt(disc);
  *lo = std::max(*lo, -b - root);
  *hi = std::min(*hi, -b + root);
  return *lo <= *hi;
}

// Corners of the lens: the points where the two circles cross (none if one disk holds the
// other or they do not meet).
int circle_crossings(const VelocityLens& l, Vec2 out[2]) {
  const Vec2 d = l.center_b - l.center_a;
  const double dist = d.norm();
  if (dist < kEps || dist > l.radius_a + l.radius_b || dist < std::abs(l.radius_a - l.radius_b))
    return 0;
  const double along =
      (l.radius_a * l.radius_a - l.radius_b * l.radius_b + dist * dist) / (2 * dist);
  const double h = std::sqrt(std::max(0.0, l.radius_a * l.radius_a - along * along));
  const Vec2 unit = d / dist, mid = l.center_a + along * unit, perp(-unit.y(), unit.x());
  out[0] = mid + h * perp;
  out[1] = mid - h * perp;
  return 2;
}

Vec2 project_to_disk(const Vec2& v, const Vec2& c, double r) {
  const Vec2 rel = v - c;
  const double n = rel.norm();
  return n <= r ? v : c + rel * (r / n);
}

// The lens point farthest along the unit vector u.
Vec2 support(const VelocityLens& l, const Vec2& u) {
  const Vec2 a = l.center_a + l.radius_a * u;
  if (l.contains(a, 1e-9)) return a;
  const Vec2 b = l.center_b + l.radius_b * u;
  if (l.contains(b, 1e-9)) return b;
  Vec2 corners[2];
  if (circle_crossings(l, corners) == 0) return l.project(a);
  return corners[0].dot(u) >= corners[1].dot(u) ? corners[0] : corners[1];
}

// The point of line `i`, inside the lens and left of lines [0, i), closest to `opt` (or
// farthest along `opt` with direction_opt). False if there is none.
bool program1(const std::vector<Line>& lines, std::size_t i, const VelocityLens& lens,
              const Vec2& opt, bool direction_opt, Vec2* result) {
  const Line& line = lines[i];
  double lo = -std::numeric_limits<double>::infinity(),
         hi = std::numeric_limits<double>::infinity();
  if (!clip_to_disk(line, lens.center_a, lens.radius_a, &lo, &hi)) return false;
  if (!clip_to_disk(line, lens.center_b, lens.radius_b, &lo, &hi)) return false;
  for (std::size_t j = 0; j < i; ++j) {
    const double denominator = det(line.direction, lines[j].direction);
    const double numerator = det(lines[j].direction, line.point - lines[j].point);
    if (std::abs(denominator) <= kEps) {
      if (numerator < 0) return false;  // parallel, and line i lies outside line j
      continue;
    }
    const double t = numerator / denominator;
    if (denominator >= 0)
      hi = std::min(hi, t);
    else
      lo = std::max(lo, t);
    if (lo > hi) return false;
  }
  double t;
  if (direction_opt)
    t = opt.dot(line.direction) > 0 ? hi : lo;
  else
    t = std::clamp(line.direction.dot(opt - line.point), lo, hi);
  *result = line.point + t * line.direction;
  return true;
}

// Incremental LP over the lines; returns the index of the first line it could not satisfy, or
// lines.size() on success.
std::size_t program2(const std::vector<Line>& lines, const VelocityLens& lens, const Vec2& opt,
                     bool direction_opt, Vec2* result) {
  *result = direction_opt ? support(lens, opt) : lens.project(opt);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (det(lines[i].direction, lines[i].point - *result) > 0) {
      const Vec2 previous = *result;
      if (!program1(lines, i, lens, opt, direction_opt, result)) {
        *result = previous;
        return i;
      }
    }
  }
  return lines.size();
}

// From line `begin` on, the robot lines cannot all hold: minimise the largest violation of
// the robot lines while the first `hard` lines (obstacles) must hold.
void program3(const std::vector<Line>& lines, std::size_t hard, std::size_t begin,
              const VelocityLens& lens, Vec2* result) {
  double distance = 0;
  for (std::size_t i = begin; i < lines.size(); ++i) {
    if (det(lines[i].direction, lines[i].point - *result) <= distance) continue;
    std::vector<Line> projected(lines.begin(), lines.begin() + static_cast<long>(hard));
    for (std::size_t j = hard; j < i; ++j) {
      Line line;
      const double d = det(lines[i].direction, lines[j].direction);
      if (std::abs(d) <= kEps) {
        if (lines[i].direction.dot(lines[j].direction) > 0) continue;  // same direction
        line.point = 0.5 * (lines[i].point + lines[j].point);
      } else {
        line.point =
            lines[i].point +
            (det(lines[j].direction, lines[i].point - lines[j].point) / d) * lines[i].direction;
      }
      line.direction = (lines[j].direction - lines[i].direction).normalized();
      projected.push_back(line);
    }
    const Vec2 previous = *result;
    const Vec2 normal(-lines[i].direction.y(), lines[i].direction.x());
    if (program2(projected, lens, normal, true, result) < projected.size()) *result = previous;
    distance = det(lines[i].direction, lines[i].point - *result);
  }
}

// The ORCA half-plane for avoiding `other` (velocity `other_v`) within `horizon`, taking the
// share `responsibility` of the avoidance (1/2 between robots, 1 against obstacles).
// `combined_radius` includes the safety margin, `contact_radius` does not. Against obstacles,
// inside the margin (but not touching) the radius shrinks to the current distance, so the line
// forbids coming closer instead of demanding a jump back out in one step, which the
// acceleration limit could not give (a random start may lie inside the margin). Between robots
// the margin keeps its full push, which keeps crowds apart.
Line orca_line(const Vec2& pos, const Vec2& vel, const Vec2& other_pos, const Vec2& other_v,
               double combined_radius, double contact_radius, double horizon, double dt,
               double responsibility, bool shrink_inside_margin) {
  const Vec2 rel_pos = other_pos - pos;
  const Vec2 rel_vel = vel - other_v;
  const double dist_sq = rel_pos.squaredNorm();
  if (dist_sq <= contact_radius * contact_radius)
    combined_radius = contact_radius;
  else if (shrink_inside_margin)
    combined_radius = std::min(combined_radius, std::sqrt(dist_sq) * (1 - 1e-9));
  const double r_sq = combined_radius * combined_radius;
  Line line;
  Vec2 u;
  if (dist_sq > r_sq) {
    // Velocity obstacle: a cone truncated by a disk of radius R / horizon at rel_pos / horizon.
    const Vec2 w = rel_vel - rel_pos / horizon;
    const double w_sq = w.squaredNorm();
    const double dot1 = w.dot(rel_pos);
    if (dot1 < 0 && dot1 * dot1 > r_sq * w_sq) {
      const double w_len = std::sqrt(w_sq);
      const Vec2 unit_w = w / w_len;
      line.direction = Vec2(unit_w.y(), -unit_w.x());
      u = (combined_radius / horizon - w_len) * unit_w;
    } else {
      const double leg = std::sqrt(dist_sq - r_sq);
      if (det(rel_pos, w) > 0) {
        line.direction = Vec2(rel_pos.x() * leg - rel_pos.y() * combined_radius,
                              rel_pos.x() * combined_radius + rel_pos.y() * leg) /
                         dist_sq;
      } else {
        line.direction = -Vec2(rel_pos.x() * leg + rel_pos.y() * combined_radius,
                               -rel_pos.x() * combined_radius + rel_pos.y() * leg) /
                         dist_sq;
      }
      u = rel_vel.dot(line.direction) * line.direction - rel_vel;
    }
  } else {
    // Already overlapping: get apart within one step.
    const Vec2 w = rel_vel - rel_pos / dt;
    const double w_len = w.norm();
    const Vec2 unit_w = w_len > kEps ? Vec2(w / w_len) : Vec2(-rel_pos.normalized());
    line.direction = Vec2(unit_w.y(), -unit_w.x());
    u = (combined_radius / dt - w_len) * unit_w;
  }
  line.point = vel + responsibility * u;
  return line;
}

}  // namespace

bool VelocityLens::contains(const Vec2& v, double tol) const {
  return (v - center_a).norm() <= radius_a + tol && (v - center_b).norm() <= radius_b + tol;
}

Vec2 VelocityLens::project(const Vec2& v) const {
  if (contains(v, 0)) return v;
  const Vec2 pa = project_to_disk(v, center_a, radius_a);
  if ((pa - center_b).norm() <= radius_b) return pa;
  const Vec2 pb = project_to_disk(v, center_b, radius_b);
  if ((pb - center_a).norm() <= radius_a) return pb;
  Vec2 corners[2];
  if (circle_crossings(*this, corners) == 0) return pb;  // cannot happen for a non-empty lens
  return (corners[0] - v).squaredNorm() <= (corners[1] - v).squaredNorm() ? corners[0] : corners[1];
}

Vec2 orca_velocity(std::size_t self, const std::vector<MovingDisk>& robots,
                   const std::vector<int>& neighbors, const std::vector<Disk>& obstacles,
                   const Vec2& preferred, const OrcaParams& p) {
  const MovingDisk& me = robots[self];
  const VelocityLens lens{Vec2::Zero(), p.max_speed, me.velocity, p.max_accel * p.dt};
  std::vector<Line> lines;
  lines.reserve(obstacles.size() + neighbors.size());
  const double contact = p.contact_radius > 0 ? p.contact_radius : p.radius;
  for (const Disk& o : obstacles) {
    const double reach = p.radius + o.radius;
    // Only obstacles that could be reached within the horizon matter.
    if ((o.center - me.position).norm() - reach > p.max_speed * p.obstacle_time_horizon) continue;
    lines.push_back(orca_line(me.position, me.velocity, o.center, Vec2::Zero(), reach,
                              contact + o.radius, p.obstacle_time_horizon, p.dt, 1.0, true));
  }
  const std::size_t obstacle_lines = lines.size();
  // Two half-planes per neighbour: "no contact within one step" (hard when the program is
  // infeasible: if both robots keep it they cannot overlap after this step) and ORCA's own
  // "no contact within the time horizon" (given up gracefully when the lens is too small).
  for (int j : neighbors) {
    const MovingDisk& other = robots[static_cast<std::size_t>(j)];
    lines.push_back(orca_line(me.position, me.velocity, other.position, other.velocity, 2 * contact,
                              2 * contact, p.dt, p.dt, 0.5, false));
  }
  const std::size_t hard = lines.size();
  for (int j : neighbors) {
    const MovingDisk& other = robots[static_cast<std::size_t>(j)];
    lines.push_back(orca_line(me.position, me.velocity, other.position, other.velocity,
                              2 * p.radius, 2 * contact, p.time_horizon, p.dt, 0.5, false));
  }
  Vec2 result;
  const std::size_t failed = program2(lines, lens, preferred, false, &result);
  if (failed >= hard && failed < lines.size()) {
    program3(lines, hard, failed, lens, &result);
  } else if (failed >= obstacle_lines && failed < hard) {
    // Even one step ahead the lens cannot keep clear of every neighbour: least violation of
    // all robot half-planes, obstacles still hard.
    program3(lines, obstacle_lines, failed, lens, &result);
  } else if (failed < obstacle_lines) {
    // The obstacles alone leave nothing (the robot comes too fast): least violation of all.
    program3(lines, 0, failed, lens, &result);
  }
  // Rounding can leave the result a hair outside a disk: the limits are exact by contract.
  return lens.project(result);
}

namespace {
std::vector<int> all_ids(std::size_t n) {
  std::vector<int> ids(n);
  for (std::size_t i = 0; i < n; ++i) ids[i] = static_cast<int>(i);
  return ids;
}
}  // namespace

NeighborGrid::NeighborGrid(const std::vector<MovingDisk>& robots, double cell)
    : NeighborGrid(robots, all_ids(robots.size()), cell) {}

NeighborGrid::NeighborGrid(const std::vector<MovingDisk>& robots, const std::vector<int>& ids,
                           double cell)
    : robots_(&robots), cell_(cell) {
  if (ids.empty()) return;
  auto at = [&](std::size_t k) -> const Vec2& {
    return robots[static_cast<std::size_t>(ids[k])].position;
  };
  Vec2 lo = at(0), hi = lo;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    lo = lo.cwiseMin(at(k));
    hi = hi.cwiseMax(at(k));
  }
  origin_ = lo;
  // Cap the grid at a few cells per robot so a sparse, wide swarm does not allocate a lot
  // (counted in double first: a tiny cell over a wide swarm must not overflow a long).
  const double cap = 4.0 * static_cast<double>(ids.size()) + 16;
  auto cells = [&](int axis) { return std::floor((hi(axis) - lo(axis)) / cell_) + 1; };
  while (cells(0) * cells(1) > cap) cell_ *= 2;
  nx_ = std::max(1L, static_cast<long>(cells(0)));
  ny_ = std::max(1L, static_cast<long>(cells(1)));
  start_.assign(static_cast<std::size_t>(nx_ * ny_ + 1), 0);
  std::vector<long> cell_index(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    long cx, cy;
    cell_index[k] = cell_of(at(k), &cx, &cy);
    ++start_[static_cast<std::size_t>(cell_index[k]) + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  items_.resize(ids.size());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < ids.size(); ++k)
    items_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_index[k])]++)] = ids[k];
}

long NeighborGrid::cell_of(const Vec2& p, long* cx, long* cy) const {
  *cx = std::clamp(static_cast<long>((p.x() - origin_.x()) / cell_), 0L, nx_ - 1);
  *cy = std::clamp(static_cast<long>((p.y() - origin_.y()) / cell_), 0L, ny_ - 1);
  return *cx * ny_ + *cy;
}

std::vector<int> NeighborGrid::near(std::size_t self, double range, int max_count) const {
  const auto& robots = *robots_;
  const Vec2& me = robots[self].position;
  long cx, cy;
  cell_of(me, &cx, &cy);
  const long reach = static_cast<long>(std::ceil(range / cell_));
  std::vector<std::pair<double, int>> found;
  for (long x = std::max(0L, cx - reach); x <= std::min(nx_ - 1, cx + reach); ++x) {
    for (long y = std::max(0L, cy - reach); y <= std::min(ny_ - 1, cy + reach); ++y) {
      const long c = x * ny_ + y;
      for (int k = start_[static_cast<std::size_t>(c)]; k < start_[static_cast<std::size_t>(c) + 1];
           ++k) {
        const int j = items_[static_cast<std::size_t>(k)];
        if (static_cast<std::size_t>(j) == self) continue;
        const double d = (robots[static_cast<std::size_t>(j)].position - me).squaredNorm();
        if (d <= range * range) found.emplace_back(d, j);
      }
    }
  }
  if (static_cast<int>(found.size()) > max_count) {
    std::nth_element(found.begin(), found.begin() + max_count, found.end());
    found.resize(static_cast<std::size_t>(max_count));
  }
  std::vector<int> ids;
  ids.reserve(found.size());
  for (const auto& f : found) ids.push_back(f.second);
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace swarmform
