# The paper's "Simple" environment: an open 20 m x 20 m x 2.5 m room.
name: simple
bounds: {min: [-10, -10, 0], max: [10, 10, 2.5]}
enclosed: true
start: {position: [0, 0, 1], yaw: 0}
