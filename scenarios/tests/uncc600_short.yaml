# UNCC-600 for 450 steps with short stall windows (tests): a distributed run with many cells
# and stall breaking, quick. The plan's assignment is kept (reassign: false) with synchronized
# arrival on: UNCC-600 itself now forms in 239 steps without a stall, this way it stalls.
name: uncc600_short
workspace: {min: [-10, -10], max: [80, 40]}
robots:
  count: 600
  radius: 0.25
  max_speed: 1.0
  max_accel: 2.0
  start: {file: ../data/uncc600/starts.csv}
patterns:
  - {file: ../data/uncc600/goals.csv, column: pattern, value: 0}   # U
  - {file: ../data/uncc600/goals.csv, column: pattern, value: 1}   # N
  - {file: ../data/uncc600/goals.csv, column: pattern, value: 2}   # C
  - {file: ../data/uncc600/goals.csv, column: pattern, value: 3}   # C
controller: {dt: 0.05, goal_tolerance: 0.02, max_steps: 450, stall_steps: 20, reassign: false,
             synchronized_arrival: true}
