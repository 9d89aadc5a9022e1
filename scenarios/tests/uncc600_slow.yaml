# UNCC-600 at V_p = 0.02 (tests): a 600-robot formation that takes about 8,000 steps, for the
# tests that stop, kill or cut off processes of a run in progress.
name: uncc600_slow
workspace: {min: [-10, -10], max: [80, 40]}
robots:
  count: 600
  radius: 0.25
  max_speed: 0.02
  max_accel: 2.0
  start: {file: ../data/uncc600/starts.csv}
patterns:
  - {file: ../data/uncc600/goals.csv, column: pattern, value: 0}   # U
  - {file: ../data/uncc600/goals.csv, column: pattern, value: 1}   # N
  - {file: ../data/uncc600/goals.csv, column: pattern, value: 2}   # C
  - {file: ../data/uncc600/goals.csv, column: pattern, value: 3}   # C
controller: {dt: 0.05, goal_tolerance: 0.02, max_steps: 12000}
