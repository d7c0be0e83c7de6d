add_executable(eaae eaae/main.cpp eaae/cmd_energy.cpp)
target_link_libraries(eaae PRIVATE eaae_io eaae_dynamics CLI11::CLI11 nlohmann_json::nlohmann_json)
