# A formation that cannot complete in the step limit: for the exit-code test.
name: stuck
workspace: {min: [0, 0], max: [40, 40]}
robots:
  count: 2
  radius: 0.5
  start: {points: [[2, 2], [4, 2]]}
patterns:
  - {placement: fixed, points: [[38, 38], [36, 38]]}
controller: {max_steps: 10}
