# The paper's Section V experiment: 32 robots of radius 1 at random starts in a 45 x 45
# workspace with two obstacles of radius 5, forming the letters Z Z U with 11, 11 and 10
# robots. The paper gives neither the obstacle positions nor V_p, a, tau or the tolerance:
# the obstacles sit off-centre on the diagonal, where the groups' optimal letters would
# otherwise fall, and the motion settings are chosen for a robot of radius 1.
name: zzu
workspace: {min: [0, 0], max: [45, 45]}
robots:
  count: 32
  radius: 1.0
  max_speed: 2.0          # V_p, units per second
  max_accel: 4.0          # a, units per second squared
  start: {random: {seed: 1}}
obstacles:
  - {center: [15, 27], radius: 5}
  - {center: [30, 17], radius: 5}
patterns:                 # one group per pattern, in this order
  - {glyph: Z, robots: 11}
  - {glyph: Z, robots: 11}
  - {glyph: U, robots: 10}
controller:
  dt: 0.05                # tau [s]
  goal_tolerance: 0.05    # a robot is at its goal within this distance
  max_steps: 20000
  time_horizon: 1.0       # ORCA horizon for other robots [s] (>= V_p / a, so braking suffices)
  obstacle_time_horizon: 1.0
  safety_margin: 0.1      # ORCA avoids with radius r * 1.1; goals are planned that far apart
solver:
  obstacle_sides: 12      # goals outside a 12-gon around each obstacle; 4 is the paper's square (16)
