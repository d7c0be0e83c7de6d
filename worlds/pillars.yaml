# The paper's "Pillars" environment: a cluttered 22 m x 22 m x 2.5 m room with sixteen
# square pillars on a 5 m lattice and four round ones on the axes.
name: pillars
bounds: {min: [-11, -11, 0], max: [11, 11, 2.5]}
enclosed: true
start: {position: [0, 0, 1], yaw: 0}
obstacles:
  - {type: box, center: [-7.5, -7.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [-7.5, -2.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [-7.5, 2.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [-7.5, 7.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [-2.5, -7.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [-2.5, -2.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [-2.5, 2.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [-2.5, 7.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [2.5, -7.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [2.5, -2.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [2.5, 2.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [2.5, 7.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [7.5, -7.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [7.5, -2.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [7.5, 2.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: box, center: [7.5, 7.5, 1.25], size: [0.8, 0.8, 2.5], yaw: 0}
  - {type: cylinder, center: [0, 5, 1.25], radius: 0.4, height: 2.5}
  - {type: cylinder, center: [0, -5, 1.25], radius: 0.4, height: 2.5}
  - {type: cylinder, center: [5, 0, 1.25], radius: 0.4, height: 2.5}
  - {type: cylinder, center: [-5, 0, 1.25], radius: 0.4, height: 2.5}
