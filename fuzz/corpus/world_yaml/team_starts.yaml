name: team
bounds: {min: [-6, -4, 0], max: [6, 4, 2.5]}
enclosed: true
start: {position: [-4.5, 0, 1], yaw: 0}
starts:
  - {position: [-4.5, -2, 1], yaw: 0}
  - {position: [-4.5, 2, 1.2], yaw: 0.5}
obstacles:
  - {type: box, center: [0, 0, 1], size: [1, 1, 2], yaw: 0.3}
