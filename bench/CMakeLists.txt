find_package(benchmark REQUIRED)
add_executable(eaae_bench bench_main.cpp bench_energy.cpp bench_mapping.cpp bench_decision.cpp bench_planning.cpp bench_world.cpp bench_tour.cpp bench_mesh_io.cpp)
target_link_libraries(eaae_bench PRIVATE eaae_dynamics eaae_io eaae_sensing eaae_mapping eaae_planning eaae_exploration benchmark::benchmark)
