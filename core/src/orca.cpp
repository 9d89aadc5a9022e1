// ORCA, written here rather than taken from RVO2: RVO2's programs allow one speed disk, while
// the paper's velocity set (22) is the lens of a speed disk and an acceleration disk, which
// changes every step of the linear programs. The half-plane construction follows the ORCA
// paper; the programs are the incremental 2-D LPs of that paper over the lens.
#include "swarmform/orca.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace swarmform {

namespace {

constexpr double kEps = 1e-12;

double det(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

using Line = OrcaLine;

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

// A straight segment from `a` to `b` (a point when they coincide).
struct Segment {
  Vec2 a{0, 0}, b{0, 0};
};

// The closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9).
void closest_points(const Segment& s1, const Segment& s2, Vec2* c1, Vec2* c2) {
  const Vec2 d1 = s1.b - s1.a, d2 = s2.b - s2.a, r = s1.a - s2.a;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= kEps && e <= kEps) {
  } else if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  *c1 = s1.a + s * d1;
  *c2 = s2.a + t * d2;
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
  Vec2 at = direction_opt ? support(lens, opt) : lens.project(opt);
  const std::size_t n = lines.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (det(lines[i].direction, lines[i].point - at) > 0) {
      Vec2 next;
      if (!program1(lines, i, lens, opt, direction_opt, &next)) {
        *result = at;
        return i;
      }
      at = next;
    }
  }
  *result = at;
  return n;
}

// From line `begin` on, the robot lines cannot all hold: minimise the largest violation of
// the robot lines while the first `hard` lines (obstacles) must hold.
void program3(const std::vector<Line>& lines, std::size_t hard, std::size_t begin,
              const VelocityLens& lens, Vec2* result) {
  double distance = 0;
  for (std::size_t i = begin; i < lines.size(); ++i) {
    if (det(lines[i].direction, lines[i].point - *result) <= distance) continue;
    thread_local std::vector<Line> projected;
    projected.assign(lines.begin(), lines.begin() + static_cast<long>(hard));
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
// `combined_radius` includes the safety margin, `contact_radius` does not. Inside the margin
// (but not touching) the radius shrinks to the current distance, so the line forbids coming
// closer instead of demanding a jump back out in one step, which the acceleration limit could
// not give (a random start may lie inside the margin). Between robots the same: goals are
// planned exactly one avoidance diameter apart, and a full push made settled robots in dense
// shapes shove each other off their goals.
// A neighbour seen from this robot: relative position and velocity, computed once for both
// of its half-planes.
struct Relative {
  Vec2 pos{0, 0}, vel{0, 0};
  double dist_sq = 0, dist = 0;
};

Relative relative(const Vec2& pos, const Vec2& vel, const Vec2& other_pos, const Vec2& other_v) {
  Relative r;
  r.pos = other_pos - pos;
  r.vel = vel - other_v;
  r.dist_sq = r.pos.squaredNorm();
  r.dist = std::sqrt(r.dist_sq);
  return r;
}

inline __attribute__((always_inline)) Line orca_line(const Relative& rel, const Vec2& vel,
                                                     double combined_radius, double contact_radius,
                                                     double inv_horizon, double inv_dt,
                                                     double responsibility) {
  if (rel.dist_sq <= contact_radius * contact_radius)
    combined_radius = contact_radius;
  else
    combined_radius = std::min(combined_radius, rel.dist * (1 - 1e-9));
  const double r_sq = combined_radius * combined_radius;
  Line line;
  Vec2 u;
  if (rel.dist_sq > r_sq) {
    // Velocity obstacle: a cone truncated by a disk of radius R / horizon at rel_pos / horizon.
    const Vec2 w = rel.vel - rel.pos * inv_horizon;
    const double w_sq = w.squaredNorm();
    const double dot1 = w.dot(rel.pos);
    if (dot1 < 0 && dot1 * dot1 > r_sq * w_sq) {
      const double w_len = std::sqrt(w_sq);
      const Vec2 unit_w = w * (1 / w_len);
      line.direction = Vec2(unit_w.y(), -unit_w.x());
      u = (combined_radius * inv_horizon - w_len) * unit_w;
    } else {
      const double leg = std::sqrt(rel.dist_sq - r_sq), inv = 1 / rel.dist_sq;
      const Vec2& p = rel.pos;
      if (det(p, w) > 0) {
        line.direction =
            Vec2(p.x() * leg - p.y() * combined_radius, p.x() * combined_radius + p.y() * leg) *
            inv;
      } else {
        line.direction =
            -Vec2(p.x() * leg + p.y() * combined_radius, -p.x() * combined_radius + p.y() * leg) *
            inv;
      }
      u = rel.vel.dot(line.direction) * line.direction - rel.vel;
    }
  } else {
    // Already overlapping: get apart within one step.
    const Vec2 w = rel.vel - rel.pos * inv_dt;
    const double w_len = w.norm();
    const Vec2 unit_w = w_len > kEps ? Vec2(w / w_len) : Vec2(-rel.pos.normalized());
    line.direction = Vec2(unit_w.y(), -unit_w.x());
    u = (combined_radius * inv_dt - w_len) * unit_w;
  }
  line.point = vel + responsibility * u;
  return line;
}

// True if every velocity of the lens lies in the line's half-plane (with room for rounding):
// such a line can never change a program's answer, and most lines of distant neighbours are.
bool redundant(const Line& line, const VelocityLens& lens) {
  return det(line.direction, line.point - lens.center_a) <= -(lens.radius_a + 1e-9) ||
         det(line.direction, line.point - lens.center_b) <= -(lens.radius_b + 1e-9);
}

// The same as d.norm() <= limit, bit for bit, with the square root only where the squares
// are too close to tell (a rounded square root is within half an ulp).
bool norm_within(const Vec2& d, double limit) {
  const double sq = d.squaredNorm(), limit_sq = limit * limit;
  if (limit >= 0 && limit_sq > 1e-280) {  // else (negative, NaN, tiny): the plain test
    if (sq < limit_sq * (1 - 1e-14)) return true;
    if (sq > limit_sq * (1 + 1e-14)) return false;
  }
  return d.norm() <= limit;
}

}  // namespace

bool VelocityLens::contains(const Vec2& v, double tol) const {
  return norm_within(v - center_a, radius_a + tol) && norm_within(v - center_b, radius_b + tol);
}

Vec2 VelocityLens::project(const Vec2& v) const {
  if (contains(v, 0)) return v;
  const Vec2 pa = project_to_disk(v, center_a, radius_a);
  if (norm_within(pa - center_b, radius_b)) return pa;
  const Vec2 pb = project_to_disk(v, center_b, radius_b);
  if (norm_within(pb - center_a, radius_a)) return pb;
  Vec2 corners[2];
  if (circle_crossings(*this, corners) == 0) return pb;  // cannot happen for a non-empty lens
  return (corners[0] - v).squaredNorm() <= (corners[1] - v).squaredNorm() ? corners[0] : corners[1];
}

double Braking::after(double speed) const {
  const double q = accel * dt;
  if (speed <= q) return 0;
  const double m = std::floor(speed / q);  // the steps at speed - q, speed - 2q, ... > 0
  return dt * (m * speed - q * m * (m + 1) / 2);
}

double Braking::per_speed(double speed) const { return speed > 0 ? reach(speed) / speed : dt; }

double Braking::speed_for(double ratio, double cap) const {
  if (per_speed(cap) <= ratio) return cap;
  if (per_speed(0) > ratio) return 0;
  double lo = 0, hi = cap;  // per_speed(lo) <= ratio < per_speed(hi)
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (per_speed(mid) <= ratio ? lo : hi) = mid;
  }
  return lo;
}

// Robot j's state after step s is (p, v); step k is computed, lag e = k - 1 - s. Its path at
// step k starts at p_{k-1} and reaches g(v_k) = reach(|v_k|) v_k / |v_k|. Each step changes
// a velocity by at most q = a tau, so |v_k - v| <= (e + 1) q (later: (s - k) q), and p_{k-1}
// is within tau q (1 + 2 + ... ) of p + e tau v. g is Lipschitz with reach' <= tau + S / a
// for speeds up to S. Both ends of the true path are then within the bound of the ends of
// the path from (p + e tau v, v), hence all of it (docs/method.md 6.3c).
StaleBound bound_stale(const MovingDisk& state, int lag, const OrcaParams& p) {
  const double q = p.max_accel * p.dt;
  const double speed = state.velocity.norm();
  const double e = std::abs(lag);
  const double terms = lag > 0 ? e * (e + 1) / 2 : e * (e - 1) / 2;
  const double dv = std::min(lag >= 0 ? (e + 1) * q : (e - 1) * q, speed + p.max_speed);
  const double shift = std::min(p.dt * q * terms, e * p.dt * (speed + p.max_speed));
  const double top = std::min(p.max_speed, speed + dv);
  StaleBound b;
  b.estimate.position = state.position + (lag * p.dt) * state.velocity;
  b.estimate.velocity = state.velocity;
  b.uncertainty = shift + (p.dt + top / p.max_accel) * dv;
  return b;
}

namespace {
double contact_radius(const OrcaParams& p) {
  return p.contact_radius > 0 ? p.contact_radius : p.radius;
}
}  // namespace

double contact_reach(const OrcaParams& p) {
  const double contact = contact_radius(p);
  return 2 * contact + 2 * Braking{p.dt, p.max_accel}.reach(p.max_speed);
}

namespace {

// The no-contact limits of one robot (docs/method.md, "No contact"). Every robot's braking
// path (brake by a tau per step along its velocity) is kept at least 2r from every other's; at
// the start all are points, at rest. This step, robot i may replace its braking path by a new
// one (move with v' for tau, then brake) that stays on its side of the slab between the two
// current paths: with n the unit vector between their closest points and gap their distance
// less 2r, i's new path may reach along n at most its old path's reach plus half the gap (all
// of it against an obstacle). Both robots compute the same n and gap from the same states, so
// the new paths are again 2r apart, during the step and after, whatever the other does within
// its own share. The new path's reach along n is reach(|v'|) (v'/|v'|).n; with |v'| <= S it
// is at most per_speed(S) v'.n, so "|v'| <= S and v'.n <= share / per_speed(S)" suffices: a
// half-plane, and the speed disk shrunk to S. S is the speed reachable this step, lowered where
// needed so that braking on (v_b) stays allowed: the constraints can always all hold.
//
// A stale neighbour (docs/method.md 6.3c) has no shared slab: its new path is only known to lie
// within `uncertainty` of its estimate's, so i keeps its new path 2r clear of all of that
// (the whole gap is i's), or, if that cannot be, brakes on: then i's path is within its old
// one, which the neighbour keeps clear of by either rule.
struct Limits {
  double speed_cap = 0;
  Vec2 braking{0, 0};  // v_b, always allowed
  bool must_brake = false;
};

// Appends the no-contact half-planes to `lines`.
Limits no_contact_limits(std::size_t self, const std::vector<MovingDisk>& robots,
                         const std::vector<int>& neighbors, const std::vector<Disk>& obstacles,
                         const OrcaParams& p, const std::vector<double>* uncertainty,
                         std::vector<Line>* lines) {
  const double contact = contact_radius(p);
  const Braking brake{p.dt, p.max_accel};
  auto path = [&](const MovingDisk& r) {
    const double speed = r.velocity.norm();
    return Segment{r.position, speed > 0
                                   ? Vec2(r.position + r.velocity * (brake.after(speed) / speed))
                                   : r.position};
  };
  const MovingDisk& me = robots[self];
  const Segment mine = path(me);
  const double speed = me.velocity.norm();
  Limits out;
  out.braking = speed > 0 ? Vec2(me.velocity * (std::max(0.0, speed - p.max_accel * p.dt) / speed))
                          : Vec2::Zero();
  out.speed_cap = std::min(p.max_speed, speed + p.max_accel * p.dt);
  struct Side {
    Vec2 n;
    double share;
  };
  thread_local std::vector<Side> sides;
  sides.clear();
  // `first` is the segment of the lower id, so both robots of a pair compute the same points.
  auto add = [&](const Segment& other, bool mine_first, double needed, double part) {
    Vec2 c_mine, c_other;
    if (part == 0) {  // a stale neighbour: all of the gap, or brake on
      closest_points(mine, other, &c_mine, &c_other);
      const Vec2 n = c_other - c_mine;
      const double d = n.norm();
      if (d < needed) {
        out.must_brake = true;
        return;
      }
      sides.push_back({n / d, std::max(0.0, (c_mine - me.position).dot(n / d)) + (d - needed)});
      return;
    }
    if (mine_first)
      closest_points(mine, other, &c_mine, &c_other);
    else
      closest_points(other, mine, &c_other, &c_mine);
    Vec2 n = c_other - c_mine;
    const double d = n.norm();
    if (d > kEps) {
      n /= d;
    } else {  // the paths cross (stale data): keep away from the other's centre
      n = other.a - me.position;
      n = n.norm() > kEps ? Vec2(n.normalized()) : Vec2(1, 0);
    }
    const double gap = std::max(0.0, d - needed);
    sides.push_back({n, std::max(0.0, (c_mine - me.position).dot(n)) + part * gap});
  };
  const double reach = brake.reach(p.max_speed);
  for (int j : neighbors) {
    const auto k = static_cast<std::size_t>(j);
    const MovingDisk& other = robots[k];
    const double rho = uncertainty ? (*uncertainty)[k] : -1;
    const double within = 2 * contact + 2 * reach + std::max(0.0, rho);
    if ((other.position - me.position).squaredNorm() > within * within) continue;
    if (rho < 0) {
      add(path(other), k > self, 2 * contact * (1 + 1e-9), 0.5);
    } else {  // its estimated path at this step: one step at its velocity, then braking
      const double s = other.velocity.norm();
      const Vec2 end =
          s > 0 ? Vec2(other.position + other.velocity * brake.per_speed(s)) : other.position;
      add(Segment{other.position, end}, true, (2 * contact + rho) * (1 + 1e-9), 0);
    }
  }
  for (const Disk& o : obstacles) {
    const double within = contact + o.radius + reach;
    if ((o.center - me.position).squaredNorm() > within * within) continue;
    add(Segment{o.center, o.center}, true, (contact + o.radius) * (1 + 1e-9), 1.0);
  }
  double ratio = brake.per_speed(out.speed_cap);
  for (const Side& side : sides) {
    const double toward = out.braking.dot(side.n);
    if (toward > 0 && ratio * toward > side.share) {
      out.speed_cap =
          std::max(out.braking.norm(), brake.speed_for(side.share / toward, out.speed_cap));
      ratio = brake.per_speed(out.speed_cap);
    }
  }
  for (const Side& side : sides) {
    // Allowed: v.n <= share / ratio, left of the line; implied by |v| <= S when that is less.
    if (side.share / ratio >= out.speed_cap) continue;
    lines->push_back({side.n * (side.share / ratio), Vec2(-side.n.y(), side.n.x())});
  }
  return out;
}

bool satisfies(const Vec2& v, const std::vector<Line>& lines, std::size_t count, double tol) {
  for (std::size_t i = 0; i < count; ++i)
    if (det(lines[i].direction, lines[i].point - v) > tol) return false;
  return true;
}

}  // namespace

OrcaProgram::OrcaProgram(std::size_t self, const std::vector<MovingDisk>& robots,
                         const std::vector<int>& neighbors, const std::vector<Disk>& obstacles,
                         const OrcaParams& p, const std::vector<double>* uncertainty,
                         const std::vector<double>* avoidance) {
  build(self, robots, neighbors, obstacles, p, uncertainty, avoidance);
}

void OrcaProgram::build(std::size_t self, const std::vector<MovingDisk>& robots,
                        const std::vector<int>& neighbors, const std::vector<Disk>& obstacles,
                        const OrcaParams& p, const std::vector<double>* uncertainty,
                        const std::vector<double>* avoidance) {
  const MovingDisk& me = robots[self];
  lines_.clear();
  const Limits limits =
      no_contact_limits(self, robots, neighbors, obstacles, p, uncertainty, &lines_);
  braking_ = limits.braking;
  must_brake_ = limits.must_brake;
  lens_ = VelocityLens{Vec2::Zero(), limits.speed_cap, me.velocity, p.max_accel * p.dt};
  safe_ = lines_.size();
  const double contact = contact_radius(p);
  const double inv_dt = 1 / p.dt;
  auto add = [&](const Line& line, std::vector<Line>& to) {
    if (!redundant(line, lens_)) to.push_back(line);
  };
  for (const Disk& o : obstacles) {
    const double reach = p.radius + o.radius;
    // Only obstacles that could be reached within the horizon matter.
    if ((o.center - me.position).norm() - reach > p.max_speed * p.obstacle_time_horizon) continue;
    add(orca_line(relative(me.position, me.velocity, o.center, Vec2::Zero()), me.velocity, reach,
                  contact + o.radius, 1 / p.obstacle_time_horizon, inv_dt, 1.0),
        lines_);
  }
  obstacle_lines_ = lines_.size();
  // Then two half-planes per neighbour: ORCA's "no contact within one step" (kept when the
  // program is infeasible, before the horizon's) and "no contact within the time horizon".
  const double speed = me.velocity.norm(), skip_factor = 2 * p.dt * 1.001;
  thread_local std::vector<Line> horizon_lines;
  horizon_lines.clear();
  const double inv_horizon = 1 / p.time_horizon;
  for (int j : neighbors) {
    const MovingDisk& other = robots[static_cast<std::size_t>(j)];
    const Relative rel = relative(me.position, me.velocity, other.position, other.velocity);
    // Every velocity of the one-step obstacle is at least (D - 2r) / tau from the origin, and
    // below (D - 2r) / (2 tau) the line is the cut-off circle's: a neighbour farther than this
    // has a redundant line (most neighbours; checked against redundant() over the circles,
    // the dense disc and ZZU: never a line that would have been kept).
    if (rel.dist - 2 * contact <= skip_factor * (rel.vel.norm() + lens_.radius_a + speed) + 1e-9)
      add(orca_line(rel, me.velocity, 2 * contact, 2 * contact, inv_dt, inv_dt, 0.5), lines_);
    const double combined =
        avoidance ? (*avoidance)[self] + (*avoidance)[static_cast<std::size_t>(j)] : 2 * p.radius;
    add(orca_line(rel, me.velocity, combined, 2 * contact, inv_horizon, inv_dt, 0.5),
        horizon_lines);
  }
  hard_ = lines_.size();
  lines_.insert(lines_.end(), horizon_lines.begin(), horizon_lines.end());
}

Vec2 OrcaProgram::solve(const Vec2& preferred) const {
  if (must_brake_) return braking_;
  Vec2 result;
  const std::size_t failed = program2(lines_, lens_, preferred, false, &result);
  if (failed >= hard_ && failed < lines_.size()) {
    program3(lines_, hard_, failed, lens_, &result);
  } else if (failed >= obstacle_lines_ && failed < hard_) {
    program3(lines_, obstacle_lines_, failed, lens_, &result);
  } else if (failed >= safe_ && failed < obstacle_lines_) {
    program3(lines_, safe_, failed, lens_, &result);
  } else if (failed < safe_) {
    result = braking_;  // only rounding can get here: the no-contact lines hold at v_b
  }
  // Rounding can leave the result a hair outside a disk: the limits are exact by contract.
  result = lens_.project(result);
  return satisfies(result, lines_, safe_, 1e-12) ? result : braking_;
}

Vec2 orca_velocity(std::size_t self, const std::vector<MovingDisk>& robots,
                   const std::vector<int>& neighbors, const std::vector<Disk>& obstacles,
                   const Vec2& preferred, const OrcaParams& p) {
  return OrcaProgram(self, robots, neighbors, obstacles, p).solve(preferred);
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
  // Cell indices fit a long whatever the cell and the spread.
  auto cells = [&](int axis) { return std::floor((hi(axis) - lo(axis)) / cell_) + 1; };
  while (cells(0) > 1e9 || cells(1) > 1e9) cell_ *= 2;
  nx_ = std::max(1L, static_cast<long>(cells(0)));
  ny_ = std::max(1L, static_cast<long>(cells(1)));
  std::vector<long> key_of(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    long cx, cy;
    key_of[k] = cell_of(at(k), &cx, &cy);
  }
  // The robots are laid out cell by cell. A box of few cells per robot gets an array of every
  // cell's start (a lookup is one load); otherwise only occupied cells are stored, in an
  // open-addressing table of at least twice as many slots as robots, so that a sparse, wide
  // swarm costs no more than a dense one.
  std::vector<int> place(ids.size());  // each robot's index in the layout
  const auto cell_count = static_cast<double>(nx_) * static_cast<double>(ny_);
  if (cell_count <= 4096.0 + 16.0 * static_cast<double>(ids.size())) {
    dense_.assign(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
    for (long key : key_of) ++dense_[static_cast<std::size_t>(key) + 1];
    for (std::size_t c = 1; c < dense_.size(); ++c) dense_[c] += dense_[c - 1];
    std::vector<int> fill(dense_.begin(), dense_.end() - 1);
    for (std::size_t k = 0; k < ids.size(); ++k)
      place[k] = fill[static_cast<std::size_t>(key_of[k])]++;
  } else {
    std::size_t size = 16;
    while (size < 2 * ids.size()) size *= 2;
    mask_ = size - 1;
    slots_.assign(size, Slot{});
    std::vector<std::size_t> slot_of(ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const std::size_t h = probe(key_of[k]);
      slots_[h].key = key_of[k];
      ++slots_[h].end;  // counts the cell's robots until the starts are laid out below
      slot_of[k] = h;
    }
    int next = 0;
    for (Slot& slot : slots_) {
      slot.start = next;
      next += slot.end;
      slot.end = slot.start;
    }
    for (std::size_t k = 0; k < ids.size(); ++k) place[k] = slots_[slot_of[k]].end++;
  }
  items_.resize(ids.size());
  positions_.resize(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const auto i = static_cast<std::size_t>(place[k]);
    items_[i] = ids[k];
    positions_[i] = at(k);
  }
}

std::size_t NeighborGrid::probe(long key) const {
  auto h =
      static_cast<std::size_t>((static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ULL) >> 32) &
      mask_;
  while (slots_[h].key != key && slots_[h].key != -1) h = (h + 1) & mask_;
  return h;
}

bool NeighborGrid::find_hashed(long key, int* start, int* end) const {
  if (slots_.empty()) return false;
  const Slot& slot = slots_[probe(key)];
  *start = slot.start;
  *end = slot.end;
  return slot.key != -1;
}

long NeighborGrid::cell_of(const Vec2& p, long* cx, long* cy) const {
  *cx = std::clamp(static_cast<long>((p.x() - origin_.x()) / cell_), 0L, nx_ - 1);
  *cy = std::clamp(static_cast<long>((p.y() - origin_.y()) / cell_), 0L, ny_ - 1);
  return *cx * ny_ + *cy;
}

std::vector<int> NeighborGrid::near(std::size_t self, double range, int max_count,
                                    double keep_range) const {
  std::vector<int> ids;
  near(self, range, max_count, keep_range, &ids);
  return ids;
}

void NeighborGrid::near(std::size_t self, double range, int max_count, double keep_range,
                        std::vector<int>* out) const {
  const Vec2 me = (*robots_)[self].position;
  long cx, cy;
  cell_of(me, &cx, &cy);
  range = std::max(range, keep_range);
  const double range_sq = range * range, keep_sq = keep_range * keep_range;
  const auto wanted = static_cast<std::size_t>(std::max(0, max_count));
  const long reach = static_cast<long>(std::ceil(range / cell_));
  // The nearest `wanted` so far, sorted by (distance, index) as RVO2 keeps its k nearest: a
  // candidate costs one comparison once the list is full, and the list's last entry bounds the
  // cells still worth a visit. Those pushed out but within keep_range go to `kept`.
  using Found = std::pair<double, int>;
  thread_local std::vector<Found> best_buffer, kept_buffer;
  if (best_buffer.size() < wanted) best_buffer.resize(wanted);
  Found* const best = best_buffer.data();
  std::vector<Found>& kept = kept_buffer;
  kept.clear();
  std::size_t count = 0;
  double bound_sq = wanted == 0 ? keep_sq : range_sq;  // nothing farther is in the answer
  const Vec2* const pos = positions_.data();
  const int* const item = items_.data();
  const int me_id = static_cast<int>(self);
  // Locals for the loop: stores into `best` could alias anything captured by reference.
  auto scan = [&](int start, int end) {
    const double mx = me.x(), my = me.y();
    double bound = bound_sq;
    std::size_t n = count;
    const Vec2* const p = pos;
    const int* const it = item;
    const int me_local = me_id;
    Found* const b = best;
    const std::size_t full = wanted;
    const double keep = keep_sq;
    for (int k = start; k < end; ++k) {
      const double ex = p[k].x() - mx, ey = p[k].y() - my;
      const double d = ex * ex + ey * ey;
      if (d > bound) continue;
      const int id = it[k];
      if (id == me_local) continue;
      const Found f{d, id};
      if (n == full) {
        if (full == 0 || !(f < b[n - 1])) {
          if (d <= keep) kept.push_back(f);
          continue;
        }
        if (b[n - 1].first <= keep) kept.push_back(b[n - 1]);
        --n;
      }
      std::size_t at = n;
      for (; at > 0 && f < b[at - 1]; --at) b[at] = b[at - 1];
      b[at] = f;
      if (++n == full) bound = std::max(keep, b[n - 1].first);
    }
    bound_sq = bound;
    count = n;
  };
  auto gap = [&](double lo, double v) {  // from v to the cell [lo, lo + cell)
    return v < lo ? lo - v : (v > lo + cell_ ? v - lo - cell_ : 0.0);
  };
  int pending_start = 0, pending_end = 0;  // cells visited, not yet scanned
  auto visit = [&](long x, long y) {
    if (x < 0 || x >= nx_ || y < 0 || y >= ny_) return;
    // Skip a cell whose every point is beyond the bound (border cells hold the robots beyond
    // the grid's box too, so they reach out without limit).
    const double x0 = origin_.x() + static_cast<double>(x) * cell_;
    const double y0 = origin_.y() + static_cast<double>(y) * cell_;
    const double dx = x == 0 || x == nx_ - 1 ? 0.0 : gap(x0, me.x());
    const double dy = y == 0 || y == ny_ - 1 ? 0.0 : gap(y0, me.y());
    if (dx * dx + dy * dy > bound_sq) return;
    const long key = x * ny_ + y;
    int start, end;
    if (!dense_.empty()) {  // the common case, without a call
      start = dense_[static_cast<std::size_t>(key)];
      end = dense_[static_cast<std::size_t>(key) + 1];
    } else if (!find_hashed(key, &start, &end)) {
      return;
    }
    if (start == end) return;
    // Cells laid out one after the other (a column's, in the dense layout) make one scan.
    if (start != pending_end) {
      if (pending_end != pending_start) scan(pending_start, pending_end);
      pending_start = start;
    }
    pending_end = end;
  };
  for (long ring = 0; ring <= reach; ++ring) {
    for (long x = cx - ring; x <= cx + ring; ++x) {
      if (x == cx - ring || x == cx + ring) {
        for (long y = cy - ring; y <= cy + ring; ++y) visit(x, y);
      } else {
        visit(x, cy - ring);
        visit(x, cy + ring);
      }
    }
    if (pending_end != pending_start) scan(pending_start, pending_end);
    pending_start = pending_end = 0;
    // Every robot not seen yet is at least `ring` cells away.
    const double done = static_cast<double>(ring) * cell_, done_sq = done * done;
    if (done_sq >= range_sq) break;
    if (count == wanted && done_sq > keep_sq && (wanted == 0 || best[count - 1].first < done_sq))
      break;
  }
  out->resize(count + kept.size());
  int* const ids = out->data();
  for (std::size_t k = 0; k < count; ++k) ids[k] = best[k].second;
  if (!kept.empty()) {
    std::sort(kept.begin(), kept.end());  // all after the list's last: the order stays (d, id)
    for (std::size_t k = 0; k < kept.size(); ++k) ids[count + k] = kept[k].second;
  }
}

}  // namespace swarmform
