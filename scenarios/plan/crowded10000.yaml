# Planning benchmark (bench/bench_plan_scale.sh): 10,000 robots of radius 0.9 at random starts,
# 100 letters of 100, crowded into 1400 x 900 (about half the room of swarm10000.yaml), so the
# letters' own optimal layouts overlap and the letters-apart rule couples most of them. At
# their least scale the letters' goal boxes cover 64 % of the workspace; with radius 1 they
# would cover 79 %, more than a packing of 100 boxes can reach.
name: crowded10000
workspace: {min: [0, 0], max: [1400, 900]}
robots:
  count: 10000
  radius: 0.9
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
