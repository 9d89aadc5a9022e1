# A pattern that cannot fit: 40 robots of radius 1 as a W in a 20 x 20 room: the letter needs ~22 of height.
name: too_big
workspace: {min: [0, 0], max: [20, 20]}
robots:
  count: 40
  radius: 1.0
  start: {random: {seed: 1}}
patterns:
  - {glyph: W, robots: 40}
