name: cloud
bounds: {min: [0, 0, 0], max: [3, 3, 2]}
start: {position: [1.5, 1.5, 1], yaw: 0}
pointcloud: {file: scene.pcd}
