# Two groups whose robots stand mixed together in the middle: each group's own optimum is a
# letter on the same spot, so the planner must move them apart (layout "separated").
name: collide
workspace: {min: [0, 0], max: [30, 30]}
robots:
  count: 12
  radius: 0.5
  start:
    points: [[13, 13], [14, 13], [15, 13], [16, 13], [17, 13], [13, 15], [14, 15], [15, 15],
             [16, 15], [17, 15], [15, 17], [15, 11]]
patterns:
  - {glyph: T, robots: 6}
  - {glyph: L, robots: 6}
