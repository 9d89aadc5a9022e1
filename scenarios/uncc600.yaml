# The 600-robot benchmark of Agarwal & Akella (ICRA 2018), used by the paper's Section V-C:
# starts on a 30 x 20 grid of spacing 1, the letters U N C C with 150 points each, robot
# radius 0.25, no obstacles. The workspace is chosen to hold the starts and the letters.
name: uncc600
workspace: {min: [-10, -10], max: [80, 40]}
robots:
  count: 600
  radius: 0.25
  max_speed: 1.0
  max_accel: 2.0
  start: {file: data/uncc600/starts.csv}
patterns:
  - {file: data/uncc600/goals.csv, column: pattern, value: 0}   # U
  - {file: data/uncc600/goals.csv, column: pattern, value: 1}   # N
  - {file: data/uncc600/goals.csv, column: pattern, value: 2}   # C
  - {file: data/uncc600/goals.csv, column: pattern, value: 3}   # C
controller: {dt: 0.05, goal_tolerance: 0.02, max_steps: 2000}   # forms in 220 (docs/results.md)
