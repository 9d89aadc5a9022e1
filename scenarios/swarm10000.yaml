# Record scale: 10,000 robots of radius 1 at random starts form 100 letters of 100 robots
# each in a roomy 1950 x 1300 workspace without obstacles (about 25,000 square units per
# letter, as swarm2000.yaml). The player's 10,000-robot browser test and the scale benchmarks
# use it; `swarmform sim` plans it in about 12 s on 2 cores (issue: planning at record scale).
name: swarm10000
workspace: {min: [0, 0], max: [1950, 1300]}
robots:
  count: 10000
  radius: 1.0
  max_speed: 2.0
  max_accel: 4.0
  start: {random: {seed: 1}}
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
  - {glyph: U, robots: 100}
  - {glyph: V, robots: 100}
  - {glyph: W, robots: 100}
  - {glyph: X, robots: 100}
  - {glyph: Y, robots: 100}
  - {glyph: Z, robots: 100}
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
  - {glyph: U, robots: 100}
  - {glyph: V, robots: 100}
  - {glyph: W, robots: 100}
  - {glyph: X, robots: 100}
  - {glyph: Y, robots: 100}
  - {glyph: Z, robots: 100}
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
  - {glyph: U, robots: 100}
  - {glyph: V, robots: 100}
  - {glyph: W, robots: 100}
  - {glyph: X, robots: 100}
  - {glyph: Y, robots: 100}
  - {glyph: Z, robots: 100}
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
  - {glyph: U, robots: 100}
  - {glyph: V, robots: 100}
controller: {dt: 0.05, goal_tolerance: 0.05, max_steps: 20000}
