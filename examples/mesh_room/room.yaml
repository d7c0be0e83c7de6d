# The store room's shelves as mesh entries in a world file: the same OBJ three times, posed.
# Fly it: eaae run --world examples/mesh_room/room.yaml
name: mesh_room
bounds: {min: [-4, -3, 0], max: [4, 3, 3]}
enclosed: true
start: {position: [0, 0, 1.0], yaw: 0}
obstacles:
  - {type: cylinder, center: [0.5, -0.8, 1.5], radius: 0.25, height: 3}
meshes:
  - {file: ../sdf_room/models/shelf/meshes/shelf.obj, pose: {position: [-2.5, 2.7, 0]}}
  - {file: ../sdf_room/models/shelf/meshes/shelf.obj, pose: {position: [2.0, 2.7, 0]}}
  - file: ../sdf_room/models/shelf/meshes/shelf.obj
    pose: {position: [3.7, -1.5, 0], rpy: [0, 0, 1.5708]}
