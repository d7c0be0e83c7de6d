add_subdirectory(core)
add_subdirectory(dynamics)
add_subdirectory(world)
add_subdirectory(sensing)
add_subdirectory(mapping)

add_subdirectory(planning)
add_subdirectory(exploration)
add_subdirectory(io)
