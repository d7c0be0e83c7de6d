# An open forest: 24 m x 24 m x 3 m, no walls or ceiling, trees taller than the volume on a
# ground slab below z = 0. Rays that miss everything leave the volume.
name: forest
bounds: {min: [-12, -12, 0], max: [12, 12, 3]}
start: {position: [0, 0, 1.2], yaw: 0}
obstacles:
  - {type: box, center: [0, 0, -0.25], size: [40, 40, 0.5]}
  - {type: cylinder, center: [-3.88, -7.68, 2.5], radius: 0.28, height: 5.0}
  - {type: cylinder, center: [-9.41, 0.79, 2.5], radius: 0.22, height: 5.0}
  - {type: cylinder, center: [-1.46, -9.46, 2.5], radius: 0.17, height: 5.0}
  - {type: cylinder, center: [-1.66, 7.19, 2.5], radius: 0.17, height: 5.0}
  - {type: cylinder, center: [-6.09, 2.80, 2.5], radius: 0.34, height: 5.0}
  - {type: cylinder, center: [1.70, -2.27, 2.5], radius: 0.35, height: 5.0}
  - {type: cylinder, center: [-9.98, 7.89, 2.5], radius: 0.21, height: 5.0}
  - {type: cylinder, center: [-7.83, -8.41, 2.5], radius: 0.21, height: 5.0}
  - {type: cylinder, center: [6.95, -7.02, 2.5], radius: 0.27, height: 5.0}
  - {type: cylinder, center: [6.48, 4.38, 2.5], radius: 0.20, height: 5.0}
  - {type: cylinder, center: [5.05, -4.67, 2.5], radius: 0.35, height: 5.0}
  - {type: cylinder, center: [-8.40, -1.80, 2.5], radius: 0.30, height: 5.0}
  - {type: cylinder, center: [3.70, 5.82, 2.5], radius: 0.26, height: 5.0}
  - {type: cylinder, center: [8.26, -4.10, 2.5], radius: 0.29, height: 5.0}
  - {type: cylinder, center: [2.08, 1.76, 2.5], radius: 0.24, height: 5.0}
  - {type: cylinder, center: [7.48, 9.78, 2.5], radius: 0.24, height: 5.0}
  - {type: cylinder, center: [3.61, -9.67, 2.5], radius: 0.29, height: 5.0}
  - {type: cylinder, center: [3.24, 10.85, 2.5], radius: 0.31, height: 5.0}
  - {type: cylinder, center: [-4.74, -2.51, 2.5], radius: 0.28, height: 5.0}
  - {type: cylinder, center: [-8.15, -5.55, 2.5], radius: 0.23, height: 5.0}
  - {type: cylinder, center: [8.17, -9.23, 2.5], radius: 0.24, height: 5.0}
  - {type: cylinder, center: [1.09, 8.43, 2.5], radius: 0.31, height: 5.0}
  - {type: cylinder, center: [-5.22, -10.91, 2.5], radius: 0.23, height: 5.0}
  - {type: cylinder, center: [-2.88, 1.46, 2.5], radius: 0.34, height: 5.0}
  - {type: cylinder, center: [4.19, 0.34, 2.5], radius: 0.27, height: 5.0}
  - {type: cylinder, center: [-9.84, -10.99, 2.5], radius: 0.18, height: 5.0}
  - {type: cylinder, center: [8.24, 2.51, 2.5], radius: 0.18, height: 5.0}
  - {type: cylinder, center: [9.92, 0.62, 2.5], radius: 0.18, height: 5.0}
