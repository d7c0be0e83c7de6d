# A warehouse: 20 m x 14 m x 5 m with rows of tall shelving and a mezzanine floor at 2.6 m, so
# the space above and below it has to be explored at different heights.
name: warehouse
bounds: {min: [-10, -7, 0], max: [10, 7, 5]}
enclosed: true
start: {position: [0, 0, 1.2], yaw: 0}
obstacles:
  - {type: box, center: [-6, 3.5, 1.75], size: [6, 1.0, 3.5]}
  - {type: box, center: [-6, -3.5, 1.75], size: [6, 1.0, 3.5]}
  - {type: box, center: [2, 4.5, 1.75], size: [6, 1.0, 3.5]}
  - {type: box, center: [2, -4.5, 1.75], size: [6, 1.0, 3.5]}
  # mezzanine deck and its posts
  - {type: box, center: [7.5, 0, 2.6], size: [5, 8, 0.2]}
  - {type: cylinder, center: [5.3, 3.7, 1.25], radius: 0.15, height: 2.5}
  - {type: cylinder, center: [5.3, -3.7, 1.25], radius: 0.15, height: 2.5}
  # crates
  - {type: box, center: [-2.5, 0, 0.6], size: [1.2, 1.2, 1.2], yaw: 0.5}
