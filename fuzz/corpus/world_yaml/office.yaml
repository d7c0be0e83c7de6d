# An office floor: 16 m x 12 m x 2.5 m, a corridor between two rows of rooms, 1.5 m doorways.
name: office
bounds: {min: [-8, -6, 0], max: [8, 6, 2.5]}
enclosed: true
start: {position: [0, 0, 1], yaw: 0}
obstacles:
  # corridor walls (y = +-1.5) with a doorway into each room
  - {type: box, center: [-6.375, 1.5, 1.25], size: [3.250, 0.15, 2.5]}
  - {type: box, center: [-1.000, 1.5, 1.25], size: [4.500, 0.15, 2.5]}
  - {type: box, center: [4.100, 1.5, 1.25], size: [2.700, 0.15, 2.5]}
  - {type: box, center: [7.475, 1.5, 1.25], size: [1.050, 0.15, 2.5]}
  - {type: box, center: [-6.375, -1.5, 1.25], size: [3.250, 0.15, 2.5]}
  - {type: box, center: [-1.000, -1.5, 1.25], size: [4.500, 0.15, 2.5]}
  - {type: box, center: [4.100, -1.5, 1.25], size: [2.700, 0.15, 2.5]}
  - {type: box, center: [7.475, -1.5, 1.25], size: [1.050, 0.15, 2.5]}
  # walls between rooms
  - {type: box, center: [-2.0, 3.75, 1.25], size: [0.15, 4.5, 2.5]}
  - {type: box, center: [4.0, 3.75, 1.25], size: [0.15, 4.5, 2.5]}
  - {type: box, center: [-2.0, -3.75, 1.25], size: [0.15, 4.5, 2.5]}
  - {type: box, center: [4.0, -3.75, 1.25], size: [0.15, 4.5, 2.5]}
  # desks and a column
  - {type: box, center: [-5.5, 4.5, 0.375], size: [1.6, 0.8, 0.75], yaw: 0.2}
  - {type: box, center: [0.5, 4.2, 0.375], size: [1.6, 0.8, 0.75]}
  - {type: box, center: [5.5, -4.5, 0.375], size: [1.6, 0.8, 0.75], yaw: -0.4}
  - {type: cylinder, center: [-5.0, -4.0, 0.9], radius: 0.3, height: 1.8}
