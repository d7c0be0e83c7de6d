# An 80 m x 80 m x 5 m hall: shelving rows, roof pillars and crates, enclosed. Written by
# examples/hall80/make_hall80.py (do not edit by hand).
name: hall80
bounds: {min: [-40, -40, 0], max: [40, 40, 5]}
enclosed: true
start: {position: [0, 0, 1], yaw: 0}
obstacles:
  - {type: box, center: [-27.00, -35.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [0.00, -35.00, 1.50], size: [26.00, 1.00, 3.00]}
  - {type: box, center: [27.00, -35.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [-27.00, -28.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [0.00, -28.00, 1.50], size: [26.00, 1.00, 3.00]}
  - {type: box, center: [27.00, -28.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [-27.00, -21.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [0.00, -21.00, 1.50], size: [26.00, 1.00, 3.00]}
  - {type: box, center: [27.00, -21.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [-27.00, -14.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [0.00, -14.00, 1.50], size: [26.00, 1.00, 3.00]}
  - {type: box, center: [27.00, -14.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [-27.00, -7.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [0.00, -7.00, 1.50], size: [26.00, 1.00, 3.00]}
  - {type: box, center: [27.00, -7.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [-27.00, 7.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [0.00, 7.00, 1.50], size: [26.00, 1.00, 3.00]}
  - {type: box, center: [27.00, 7.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [-27.00, 14.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [0.00, 14.00, 1.50], size: [26.00, 1.00, 3.00]}
  - {type: box, center: [27.00, 14.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [-27.00, 21.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [0.00, 21.00, 1.50], size: [26.00, 1.00, 3.00]}
  - {type: box, center: [27.00, 21.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [-27.00, 28.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [0.00, 28.00, 1.50], size: [26.00, 1.00, 3.00]}
  - {type: box, center: [27.00, 28.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [-27.00, 35.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: box, center: [0.00, 35.00, 1.50], size: [26.00, 1.00, 3.00]}
  - {type: box, center: [27.00, 35.00, 1.50], size: [22.00, 1.00, 3.00]}
  - {type: cylinder, center: [-30.00, -24.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [-30.00, -10.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [-30.00, 10.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [-30.00, 24.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [-15.00, -24.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [-15.00, -10.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [-15.00, 10.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [-15.00, 24.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [0.00, -24.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [0.00, -10.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [0.00, 10.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [0.00, 24.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [15.00, -24.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [15.00, -10.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [15.00, 10.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [15.00, 24.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [30.00, -24.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [30.00, -10.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [30.00, 10.50, 2.50], radius: 0.35, height: 5.00}
  - {type: cylinder, center: [30.00, 24.50, 2.50], radius: 0.35, height: 5.00}
  - {type: box, center: [-20.00, -2.00, 0.60], size: [1.60, 1.20, 1.20], yaw: -0.40}
  - {type: box, center: [-6.00, 2.50, 0.60], size: [1.60, 1.20, 1.20], yaw: 0.30}
  - {type: box, center: [9.00, -1.50, 0.60], size: [1.60, 1.20, 1.20], yaw: -0.40}
  - {type: box, center: [22.00, 2.00, 0.60], size: [1.60, 1.20, 1.20], yaw: 0.30}
  - {type: box, center: [-38.00, 12.00, 0.60], size: [1.60, 1.20, 1.20], yaw: -0.40}
  - {type: box, center: [38.00, -12.00, 0.60], size: [1.60, 1.20, 1.20], yaw: 0.30}
