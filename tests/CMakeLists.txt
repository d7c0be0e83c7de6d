find_package(GTest REQUIRED)
include(GoogleTest)

# Scenes the tests make themselves (point clouds sampled from known shapes), and the one way to
# the optional scenes outside the repository (EAAE_SCENES_DIR).
add_library(eaae_test_support STATIC support/scene_files.cpp support/mesh_files.cpp)
target_link_libraries(eaae_test_support PUBLIC eaae_core eaae_world PRIVATE fmt::fmt)
target_include_directories(eaae_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# eaae_test(NAME SOURCES ... DEPS ... [LABELS ...]): one GoogleTest executable per module.
function(eaae_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} eaae_test_support GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    EAAE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EAAE_CLI="$<TARGET_FILE:eaae>")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  # Whole missions start first, so that on a clean build (no timings kept from an earlier run)
  # the short tests fill in round them rather than a long one starting last.
  set(cost 0)
  if(T_LABELS STREQUAL "integration")
    set(cost 10)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" COST ${cost} DISCOVERY_TIMEOUT 60)
  if(T_LABELS STREQUAL "unit")
    add_dependencies(eaae_unit_tests ${name})
  endif()
endfunction()
# The unit tests alone, which is all the sanitizer build makes (`make test-sanitizers`).
add_custom_target(eaae_unit_tests)

eaae_test(test_core SOURCES core/test_trajectory.cpp core/test_trajectory_csv.cpp core/test_parallel.cpp core/test_registry.cpp DEPS eaae_core fmt::fmt)
eaae_test(test_dynamics SOURCES dynamics/test_models.cpp dynamics/test_energy.cpp dynamics/test_battery.cpp dynamics/test_plant.cpp dynamics/test_cells.cpp dynamics/test_wind.cpp dynamics/test_power_meter.cpp dynamics/test_rotor_aero.cpp dynamics/test_imu.cpp
          DEPS eaae_dynamics eaae_io)
# The CLI and mission tests run the Release binary; the sanitizer build runs the unit tests only.
if(NOT EAAE_SANITIZE)
  eaae_test(test_cli SOURCES cli/test_cli.cpp cli/test_cli_world.cpp cli/test_cli_hostile.cpp cli/test_cli_mesh_bounds.cpp cli/test_cli_mcap.cpp cli/cli_runner.cpp
            DEPS eaae_core eaae_mapping eaae_experiments LABELS cli)
  add_dependencies(test_cli eaae)
endif()
eaae_test(test_estimation SOURCES estimation/test_wind_mass_filter.cpp estimation/test_energy_calibration.cpp estimation/test_pack_estimator.cpp estimation/test_wind_map.cpp
          estimation/test_tracking_margin.cpp DEPS eaae_estimation)
eaae_test(test_world SOURCES world/test_world.cpp DEPS eaae_world eaae_sensing)
eaae_test(test_mapping SOURCES mapping/test_mapping.cpp mapping/test_voxel_pages.cpp DEPS eaae_mapping eaae_io eaae_sensing)
add_library(eaae_test_rooms STATIC support/room_scenes.cpp)
target_link_libraries(eaae_test_rooms PUBLIC eaae_world eaae_mapping PRIVATE eaae_io eaae_sensing fmt::fmt)
target_include_directories(eaae_test_rooms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
eaae_test(test_io SOURCES io/test_world_io.cpp io/test_config_yaml.cpp io/test_mesh_world.cpp io/test_sdf_world.cpp io/test_mcap.cpp DEPS eaae_io eaae_sensing eaae_test_rooms fmt::fmt)
eaae_test(test_planning SOURCES planning/test_planner.cpp planning/test_local_planner.cpp DEPS eaae_planning)
eaae_test(test_exploration SOURCES exploration/test_exploration.cpp exploration/test_way_home.cpp exploration/test_tour.cpp exploration/test_incremental_clusters.cpp exploration/test_incremental_flight.cpp exploration/test_team_assignment.cpp DEPS eaae_exploration eaae_io eaae_sensing)
# Whole missions: minutes of simulated flight each, run in the Release build only.
if(NOT EAAE_SANITIZE)
  eaae_test(test_missions SOURCES cli/test_cli_run.cpp cli/cli_runner.cpp DEPS eaae_core yaml-cpp fmt::fmt LABELS integration)
  add_dependencies(test_missions eaae)
endif()
eaae_test(test_experiments SOURCES experiments/test_results.cpp experiments/test_plots.cpp experiments/test_run_mcap.cpp DEPS eaae_experiments)
if(NOT EAAE_SANITIZE)
  eaae_test(test_batch SOURCES cli/test_cli_batch.cpp cli/cli_runner.cpp DEPS eaae_experiments LABELS integration)
  add_dependencies(test_batch eaae)
endif()
eaae_test(test_fuzz_corpus SOURCES fuzz/test_corpus.cpp DEPS eaae_fuzz_entries)
if(NOT EAAE_SANITIZE)
  eaae_test(test_soak SOURCES cli/test_cli_soak.cpp cli/cli_runner.cpp DEPS eaae_experiments LABELS integration)
  add_dependencies(test_soak eaae)
endif()
if(NOT EAAE_SANITIZE)
  eaae_test(test_mission SOURCES mission/test_mission.cpp mission/test_mission_state.cpp
          mission/test_mission_estimation.cpp mission/test_team.cpp DEPS eaae_mission LABELS integration)
endif()
# The optional scenes outside the repository (EAAE_SCENES_DIR): skipped, with the reason, when
# it is unset. `.ci/run` runs them apart from the clone-alone `make test`.
if(NOT EAAE_SANITIZE)
  eaae_test(test_shared_scenes SOURCES shared/test_shared_scenes.cpp cli/cli_runner.cpp
            DEPS eaae_io eaae_sensing LABELS shared)
  add_dependencies(test_shared_scenes eaae)
endif()

# The replay page in Debian's chromium, headless (Release build only: it runs the CLI).
if(NOT EAAE_SANITIZE)
  add_test(NAME replay_page_in_chromium
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/viewer)
  set_tests_properties(replay_page_in_chromium PROPERTIES LABELS browser TIMEOUT 900 COST 90
                       ENVIRONMENT "EAAE_CLI=$<TARGET_FILE:eaae>")
endif()

# run.mcap read by an independent reader: @mcap/core from npm, pinned by tests/mcap_reader's
# package-lock.json and installed there by scripts/install-deps.sh. Without node or the package
# it fails, never skips (Release build only: it runs the CLI).
if(NOT EAAE_SANITIZE)
  find_program(EAAE_NODE node)
  if(EAAE_NODE)
    add_test(NAME mcap_npm_reader
             COMMAND ${EAAE_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/mcap_reader/test_run_mcap.mjs)
  else()
    add_test(NAME mcap_npm_reader COMMAND sh -c
             "echo 'node not found: scripts/install-deps.sh installs nodejs' >&2; exit 1")
  endif()
  set_tests_properties(mcap_npm_reader PROPERTIES LABELS npm TIMEOUT 300 COST 20
                       ENVIRONMENT "EAAE_CLI=$<TARGET_FILE:eaae>")
endif()

# The Python module with Debian's python3 and pytest (built unless the sanitizers are on).
if(EAAE_BUILD_PYTHON AND NOT EAAE_SANITIZE)
  add_test(NAME python_module
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES LABELS python TIMEOUT 1200 COST 100
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;EAAE_CLI=$<TARGET_FILE:eaae>")
endif()

# Installing: a consumer project built against the installed prefix alone, and the Debian
# package unpacked and run (Release build only).
if(EAAE_INSTALL AND NOT EAAE_SANITIZE)
  add_subdirectory(install)
endif()
