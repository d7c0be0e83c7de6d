find_package(benchmark REQUIRED)
add_executable(eaae_bench bench_main.cpp bench_energy.cpp)
target_link_libraries(eaae_bench PRIVATE eaae_dynamics benchmark::benchmark)
