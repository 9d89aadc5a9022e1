# A swarm-scale formation: 2,000 robots of radius 1 at random starts form 20 letters of 100
# robots each in a roomy 600 x 400 workspace without obstacles. The distributed run's scale
# benchmark (bench/bench_wire.sh) and its multi-host test use it.
name: swarm2000
workspace: {min: [0, 0], max: [600, 400]}
robots:
  count: 2000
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
controller: {dt: 0.05, goal_tolerance: 0.05, max_steps: 20000}
# The exact layout search of these 20 letters takes about 5 s here, and gets half the time
# limit: with the default 10 s it sits at the edge, and a limit that binds makes the layout
# depend on how loaded the machine is (a run's coordinator then plans other goals than sim).
solver: {time_limit: 120}
