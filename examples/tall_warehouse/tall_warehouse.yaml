# A tall warehouse, not built in (the tour policies' held-out world in docs/results_beyond.md):
# 22 m x 14 m x 8 m, three rows of racking 6.5 m high with aisles between them, a mezzanine deck
# at 3.4 m along one end and a gantry beam at 6 m across the other. The space above the racks,
# the aisles at every height and the levels above and below the deck must each be flown.
name: tall_warehouse
bounds: {min: [-11, -7, 0], max: [11, 7, 8]}
enclosed: true
start: {position: [-8.5, 0, 1.2], yaw: 0}
obstacles:
  # racking: three rows along x, 1.2 m deep, with a cross aisle at x = 1
  - {type: box, center: [-3.5, 4.0, 3.25], size: [8, 1.2, 6.5]}
  - {type: box, center: [-3.5, 0.0, 3.25], size: [8, 1.2, 6.5]}
  - {type: box, center: [-3.5, -4.0, 3.25], size: [8, 1.2, 6.5]}
  - {type: box, center: [4.5, 4.0, 3.25], size: [5, 1.2, 6.5]}
  - {type: box, center: [4.5, -4.0, 3.25], size: [5, 1.2, 6.5]}
  # mezzanine deck at the far end and its posts
  - {type: box, center: [9.0, 0, 3.4], size: [4, 14, 0.2]}
  - {type: cylinder, center: [7.2, 5.5, 1.65], radius: 0.15, height: 3.3}
  - {type: cylinder, center: [7.2, -5.5, 1.65], radius: 0.15, height: 3.3}
  - {type: cylinder, center: [7.2, 0.0, 1.65], radius: 0.15, height: 3.3}
  # a gantry beam across the start end, and crates on the floor
  - {type: box, center: [-9.0, 0, 6.0], size: [0.4, 14, 0.4]}
  - {type: box, center: [1.0, 1.8, 0.6], size: [1.2, 1.2, 1.2], yaw: 0.4}
  - {type: box, center: [4.5, 0.0, 0.5], size: [2.0, 1.0, 1.0]}
