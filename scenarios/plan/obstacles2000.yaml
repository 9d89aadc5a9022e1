# Planning benchmark (bench/bench_plan_scale.sh): swarm2000.yaml (2,000 robots, 20 letters of
# 100, 600 x 400) with a dozen round obstacles of radius 3 to 6 scattered over the workspace.
name: obstacles2000
workspace: {min: [0, 0], max: [600, 400]}
robots:
  count: 2000
  radius: 1.0
  max_speed: 2.0
  max_accel: 4.0
  start: {random: {seed: 1}}
obstacles:
  - {center: [286.8, 250.4], radius: 5.0}
  - {center: [114.2, 43.5], radius: 4.1}
  - {center: [182.5, 299.3], radius: 5.1}
  - {center: [352.8, 218.6], radius: 5.0}
  - {center: [115.6, 180.8], radius: 3.5}
  - {center: [511.1, 58.8], radius: 5.5}
  - {center: [78.8, 259.8], radius: 4.0}
  - {center: [250.4, 309.6], radius: 3.1}
  - {center: [71.6, 332.8], radius: 4.5}
  - {center: [202.5, 238.9], radius: 3.5}
  - {center: [402.4, 56.4], radius: 3.5}
  - {center: [464.2, 168.2], radius: 4.3}
patterns:
  - {glyph: A, robots: 100}
  - {glyph: B, robots: 100}
  - {glyph: C, robots: 100}
  - {glyph: D, robots: 100}
  - {glyph: E, robots: 100}
  - {glyph: F, robots: 100}
  - {glyph: G, robots: 100}
  - {glyph: H, robots: 100}
  - {glyph: I, robots: 100}
  - {glyph: J, robots: 100}
  - {glyph: K, robots: 100}
  - {glyph: L, robots: 100}
  - {glyph: M, robots: 100}
  - {glyph: N, robots: 100}
  - {glyph: O, robots: 100}
  - {glyph: P, robots: 100}
  - {glyph: Q, robots: 100}
  - {glyph: R, robots: 100}
  - {glyph: S, robots: 100}
  - {glyph: T, robots: 100}
controller: {dt: 0.05, goal_tolerance: 0.05, max_steps: 20000}
