# One robot whose goal lies straight behind an obstacle.
name: behind_obstacle
workspace: {min: [0, 0], max: [20, 20]}
robots:
  count: 1
  radius: 0.5
  start: {points: [[2, 10]]}
obstacles:
  - {center: [10, 10], radius: 3}
patterns:
  - {placement: fixed, points: [[18, 10]]}
controller: {reassign: false, max_steps: 4000}
