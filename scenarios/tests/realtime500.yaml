# 500 robots of radius 1 at random starts form five letters of 100 in a 400 x 250 workspace:
# the realtime tests' swarm (tests/test_realtime.cpp), hosted by ten robot agents whose
# robots meet at the borders between them.
name: realtime500
workspace: {min: [0, 0], max: [400, 250]}
robots:
  count: 500
  radius: 1.0
  max_speed: 2.0
  max_accel: 4.0
  start: {random: {seed: 5}}
patterns:
  - {glyph: S, robots: 100}
  - {glyph: W, robots: 100}
  - {glyph: A, robots: 100}
  - {glyph: R, robots: 100}
  - {glyph: M, robots: 100}
controller: {dt: 0.05, goal_tolerance: 0.05, max_steps: 4000}
