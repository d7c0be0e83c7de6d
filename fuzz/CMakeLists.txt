# libFuzzer targets, one per parser (clang only: configure with -DEAAE_FUZZ=ON and clang++).
# `make fuzz` builds them in the sanitizer build (build-asan/) and runs each for a bounded time on a copy of its corpus.
add_library(eaae_fuzz_entries STATIC fuzz_entries.cpp)
target_link_libraries(eaae_fuzz_entries PUBLIC eaae_io eaae_experiments)
target_include_directories(eaae_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

if(EAAE_FUZZ)
  # `fuzz_targets` builds every one (the Makefile's `make fuzz` asks for it).
  add_custom_target(fuzz_targets)
  foreach(pair world_yaml:WorldYaml pcd:Pcd trajectory_csv:TrajectoryCsv config_yaml:ConfigYaml
               quadrotor_yaml:QuadrotorYaml results_csv:ResultsCsv mesh_stl:MeshStl
               mesh_obj:MeshObj mesh_ply:MeshPly mesh_dae:MeshDae sdf_world:SdfWorld mcap:Mcap)
    string(REPLACE ":" ";" parts ${pair})
    list(GET parts 0 name)
    list(GET parts 1 entry)
    add_executable(fuzz_${name} fuzz_main.cpp)
    target_compile_definitions(fuzz_${name} PRIVATE EAAE_FUZZ_ENTRY=${entry})
    target_link_libraries(fuzz_${name} PRIVATE eaae_fuzz_entries)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets fuzz_${name})
  endforeach()
endif()
