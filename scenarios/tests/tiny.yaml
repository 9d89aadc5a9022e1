# A small scenario for quick tests: 8 robots, one obstacle, two letters.
name: tiny
workspace: {min: [0, 0], max: [20, 20]}
robots:
  count: 8
  radius: 0.5
  start: {random: {seed: 5}}
obstacles:
  - {center: [10, 10], radius: 2}
patterns:
  - {glyph: I, robots: 4}
  - {glyph: V, robots: 4}
