# Planning benchmark (bench/bench_plan_scale.sh): 16,000 robots of radius 1 at random starts,
# 16 letters of 1,000 points each (the size of a record drone show), in a roomy 6000 x 4000
# workspace.
name: letters16000
workspace: {min: [0, 0], max: [6000, 4000]}
robots:
  count: 16000
  radius: 1.0
  max_speed: 2.0
  max_accel: 4.0
  start: {random: {seed: 1}}
patterns:
  - {glyph: A, robots: 1000}
  - {glyph: B, robots: 1000}
  - {glyph: C, robots: 1000}
  - {glyph: D, robots: 1000}
  - {glyph: E, robots: 1000}
  - {glyph: F, robots: 1000}
  - {glyph: G, robots: 1000}
  - {glyph: H, robots: 1000}
  - {glyph: I, robots: 1000}
  - {glyph: J, robots: 1000}
  - {glyph: K, robots: 1000}
  - {glyph: L, robots: 1000}
  - {glyph: M, robots: 1000}
  - {glyph: N, robots: 1000}
  - {glyph: O, robots: 1000}
  - {glyph: P, robots: 1000}
controller: {dt: 0.05, goal_tolerance: 0.05, max_steps: 20000}
