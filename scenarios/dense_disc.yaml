# The dense-shape benchmark (docs/results.md, "Dense shapes"): a filled disc of 293 goals on a
# lattice 2 r (1 + margin) = 0.55 apart, placed fixed on the far side of a block of starts
# packed 0.6 apart (scenarios/data/dense/make.py writes both).
name: dense_disc
workspace: {min: [-3, -15], max: [30, 15]}
robots:
  count: 293
  radius: 0.25
  max_speed: 1.0
  max_accel: 2.0
  start: {file: data/dense/disc_starts.csv}
patterns:
  - {file: data/dense/disc_goals.csv, placement: fixed}
controller: {dt: 0.05, goal_tolerance: 0.02, max_steps: 2000}
