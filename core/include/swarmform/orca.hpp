// Optimal reciprocal collision avoidance (van den Berg, Guy, Lin, Manocha 2011), the "RVO" of
// the paper's eq. (20)-(23), for disk robots and static disk obstacles, with the velocity set
// of eq. (22): the intersection of the speed disk |v'| <= V_p and the acceleration disk
// |v' - v| <= a * tau. Both limits hold exactly for every velocity this returns.
#pragma once

#include <vector>

#include "swarmform/geometry.hpp"

namespace swarmform {

struct OrcaParams {
  double radius = 1;          // the robots' radius used for avoidance (with any margin)
  double contact_radius = 0;  // the true radius, for the one-step no-contact lines (0: radius)
  double max_speed = 2;       // V_p
  double max_accel = 4;       // a
  double dt = 0.05;           // tau
  double time_horizon = 2;    // for other robots [s]
  double obstacle_time_horizon = 2;
  double neighbor_dist = 10;  // robots farther than this are ignored
  int max_neighbors = 16;     // the nearest this many, taken nearest first
};

struct MovingDisk {
  Vec2 position{0, 0};
  Vec2 velocity{0, 0};
};

// Braking at the acceleration limit: from speed s the next steps go at s - a tau,
// s - 2 a tau, ... along the same direction, until at rest.
struct Braking {
  double dt = 0.05, accel = 4;
  double after(double speed) const;  // the distance covered braking from `speed`
  // Moving at `speed` for one step, then braking.
  double reach(double speed) const { return speed * dt + after(speed); }
  double per_speed(double speed) const;  // reach(s) / s, non-decreasing (dt at 0)
  // The largest speed <= cap with per_speed <= ratio (0 if none).
  double speed_for(double ratio, double cap) const;
};

// A neighbour this robot does not step with on the same states (a realtime run: another
// process's robot, heard late or early). From its state after step s, for step k (lag = k - 1 -
// s, not 0): `estimate` is its state after step k - 1 as if it had kept its velocity, and
// whatever it does within its limits, the path it commits to at step k (move one step, then
// brake) lies within `uncertainty` of the path `estimate` would commit to (docs/method.md 6.3c).
struct StaleBound {
  MovingDisk estimate;
  double uncertainty = 0;
};
StaleBound bound_stale(const MovingDisk& state, int lag, const OrcaParams& params);

// Every robot within this distance gets a no-contact line (2 r plus two full braking reaches):
// farther ones cannot touch it this step whatever both do.
double contact_reach(const OrcaParams& params);

// Lens of the allowed velocities: speed disk and acceleration disk. Exposed for tests.
struct VelocityLens {
  Vec2 center_a{0, 0};
  double radius_a = 0;
  Vec2 center_b{0, 0};
  double radius_b = 0;
  bool contains(const Vec2& v, double tol = 1e-12) const;
  Vec2 project(const Vec2& v) const;  // nearest allowed velocity
};

// A half-plane of velocities: those left of the directed line (det(direction, v - point) >= 0).
struct OrcaLine {
  Vec2 point{0, 0};
  Vec2 direction{1, 0};
};

// One robot's velocity program for this step (the half-planes of orca_velocity), built once
// and solved for one preferred velocity or more.
class OrcaProgram {
 public:
  // `uncertainty` (by robot index, or null for none): < 0 for a robot stepped on the same
  // states as this one (its state after the last step, exact), else the robot's entry in
  // `robots` is a StaleBound's estimate with that uncertainty.
  // `avoidance` (by robot index, or null: params.radius for every robot): each robot's radius
  // for the horizon half-planes, between the true radius and params.radius; a pair avoids
  // with the sum of its two (docs/method.md 6.3d: robots settling at their goals).
  OrcaProgram(std::size_t self, const std::vector<MovingDisk>& robots,
              const std::vector<int>& neighbors, const std::vector<Disk>& obstacles,
              const OrcaParams& params, const std::vector<double>* uncertainty = nullptr,
              const std::vector<double>* avoidance = nullptr);
  OrcaProgram() = default;
  // The same as constructing anew, keeping the memory of the last program (one per thread
  // serves every robot of a step without an allocation).
  void build(std::size_t self, const std::vector<MovingDisk>& robots,
             const std::vector<int>& neighbors, const std::vector<Disk>& obstacles,
             const OrcaParams& params, const std::vector<double>* uncertainty = nullptr,
             const std::vector<double>* avoidance = nullptr);
  Vec2 solve(const Vec2& preferred) const;

 private:
  std::vector<OrcaLine> lines_;  // no-contact, obstacles, one step, horizon
  std::size_t safe_ = 0, obstacle_lines_ = 0, hard_ = 0;  // where each kind ends
  VelocityLens lens_;
  Vec2 braking_{0, 0};
  bool must_brake_ = false;  // a stale neighbour too close to be kept clear of: brake on
};

// The new velocity of robot `self` (an index into `robots`): the velocity of the allowed set
// closest to `preferred` outside every ORCA half-plane of its neighbours and the obstacles.
// `neighbors` are indices into `robots` (not `self`), in an order that depends on the states
// alone (robot_step: nearest first, as NeighborGrid::near gives them); they must include
// every robot within contact_reach(). Whatever the settings, the velocity keeps the robot's
// braking path clear of its neighbours' and the obstacles (no contact, ever, if every robot
// steps with it on the same states); if ORCA's half-planes then leave nothing, the velocity that
// least violates the robots' half-planes while keeping the obstacles' is taken (RVO2's third
// program), still inside both disks.
Vec2 orca_velocity(std::size_t self, const std::vector<MovingDisk>& robots,
                   const std::vector<int>& neighbors, const std::vector<Disk>& obstacles,
                   const Vec2& preferred, const OrcaParams& params);

// A uniform grid over robot positions for the neighbour search. A query keeps the nearest
// robots and returns them nearest first, ties by index, so results never depend on insertion
// order.
class NeighborGrid {
 public:
  NeighborGrid(const std::vector<MovingDisk>& robots, double cell);
  // Over the robots `ids` only (a robot agent knows its neighbours, not the whole swarm). The
  // answer of near() depends only on which robots are within range, never on the grid, so it
  // is the same as over all robots when every robot within range is among `ids`.
  NeighborGrid(const std::vector<MovingDisk>& robots, const std::vector<int>& ids, double cell);
  // The up to `max_count` nearest robots within `range` of robot `self` (by distance, then
  // index), and beyond that count every robot within `keep_range`, all nearest first (ties by
  // index). `self` need not be in the grid.
  std::vector<int> near(std::size_t self, double range, int max_count, double keep_range = 0) const;
  void near(std::size_t self, double range, int max_count, double keep_range,
            std::vector<int>* out) const;  // the same into `out`, which keeps its memory

 private:
  const std::vector<MovingDisk>* robots_;
  double cell_;
  Vec2 origin_{0, 0};
  long nx_ = 1, ny_ = 1;
  struct Slot {
    long key = -1;           // x * ny_ + y of an occupied cell, -1 for a free slot
    int start = 0, end = 0;  // its robots: items_[start .. end)
  };
  std::vector<int> dense_;   // when the box has few cells: cell c holds [dense_[c], dense_[c + 1])
  std::vector<Slot> slots_;  // otherwise the occupied cells, hashed
  std::size_t mask_ = 0;
  std::vector<int> items_;  // robot ids by cell
  Points positions_;        // their positions, in the same order (read without a jump)
  long cell_of(const Vec2& p, long* cx, long* cy) const;
  std::size_t probe(long key) const;  // the slot holding `key`, or the free one it would take
  bool find_hashed(long key, int* start, int* end) const;  // false for an empty cell
};

}  // namespace swarmform
