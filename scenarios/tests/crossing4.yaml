# A four-way crossing: four robots from the four sides, each to the opposite side.
name: crossing4
workspace: {min: [0, 0], max: [20, 20]}
robots:
  count: 4
  radius: 0.5
  start: {points: [[2, 10], [18, 10], [10, 2], [10, 18]]}
patterns:
  - {placement: fixed, points: [[18, 10], [2, 10], [10, 18], [10, 2]]}
controller: {reassign: false, max_steps: 4000}
