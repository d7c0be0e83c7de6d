add_subdirectory(core)
add_subdirectory(dynamics)
add_subdirectory(io)
