name: small
bounds: {min: [-2, -2, 0], max: [2, 2, 2]}
enclosed: true
start: {position: [0, 0, 1], yaw: 0.5}
obstacles:
  - {type: box, center: [1, 1, 1], size: [0.4, 0.4, 2], yaw: 0.3}
  - {type: cylinder, center: [-1, 1, 1], radius: 0.2, height: 2}
