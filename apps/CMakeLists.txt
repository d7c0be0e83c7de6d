add_executable(eaae eaae/main.cpp eaae/parse_util.cpp eaae/cmd_worlds.cpp eaae/cmd_energy.cpp eaae/cmd_plant.cpp
                    eaae/cmd_scan.cpp eaae/cmd_decide.cpp eaae/cmd_run.cpp eaae/cmd_batch.cpp
                    eaae/cmd_config.cpp eaae/cmd_view.cpp eaae/cmd_export.cpp)
target_link_libraries(eaae PRIVATE eaae_io eaae_dynamics eaae_sensing eaae_mapping eaae_exploration eaae_mission eaae_experiments CLI11::CLI11
                      nlohmann_json::nlohmann_json)
