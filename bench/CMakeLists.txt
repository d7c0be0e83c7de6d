find_package(benchmark REQUIRED)
add_executable(eaae_bench bench_main.cpp bench_energy.cpp bench_mapping.cpp)
target_link_libraries(eaae_bench PRIVATE eaae_dynamics eaae_io eaae_sensing eaae_mapping benchmark::benchmark)
