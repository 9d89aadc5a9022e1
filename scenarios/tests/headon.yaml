# Two robots head-on on one line, swapping places (fixed goals, no re-assignment).
name: headon
workspace: {min: [0, 0], max: [20, 10]}
robots:
  count: 2
  radius: 0.5
  start: {points: [[2, 5], [18, 5]]}
patterns:
  - {placement: fixed, points: [[18, 5], [2, 5]]}
controller: {reassign: false, max_steps: 4000}
