# The plotting script is compiled in, so the binary draws figures wherever it is copied.
file(READ ${PROJECT_SOURCE_DIR}/scripts/eaae_plots.py EAAE_PLOT_SCRIPT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/eaae_plots.py)
configure_file(plot_script.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/plot_script.cpp @ONLY)

eaae_module(experiments
  SOURCES results.cpp process.cpp plots.cpp batch.cpp report.cpp paper_results.cpp run_mcap.cpp
          foxglove_schemas.cpp
          api.cpp ${CMAKE_CURRENT_BINARY_DIR}/plot_script.cpp
  DEPS eaae_mission eaae_io nlohmann_json::nlohmann_json fmt::fmt)

# The replay page with three.js (Debian's libjs-three) inlined, so it opens offline. No address
# the page could fetch stays in it: the libraries' URLs in comments and credits lose their
# scheme; XML namespace strings (which name, never fetch) are kept.
find_file(EAAE_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH REQUIRED)
find_file(EAAE_ORBIT_JS OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls
          NO_DEFAULT_PATH REQUIRED)
file(READ ${EAAE_THREE_JS} eaae_three)
file(READ ${EAAE_ORBIT_JS} eaae_orbit)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/replay_page.html eaae_page)
foreach(v eaae_three eaae_orbit)
  string(REPLACE "http://www.w3.org/" "@EAAE_W3@" ${v} "${${v}}")
  string(REPLACE "https://" "" ${v} "${${v}}")
  string(REPLACE "http://" "" ${v} "${${v}}")
  string(REPLACE "@EAAE_W3@" "http://www.w3.org/" ${v} "${${v}}")
endforeach()
string(REPLACE "@THREE_JS@" "${eaae_three}" eaae_page "${eaae_page}")
string(REPLACE "@ORBIT_CONTROLS_JS@" "${eaae_orbit}" eaae_page "${eaae_page}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/replay_page.cpp.new
     "// Generated from src/experiments/replay_page.html and libjs-three.\n"
     "namespace eaae {\nextern const char* const kReplayPage;\n"
     "const char* const kReplayPage = R\"eaae_page(${eaae_page})eaae_page\";\n}\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/replay_page.cpp.new
               ${CMAKE_CURRENT_BINARY_DIR}/replay_page.cpp COPYONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/replay_page.html ${EAAE_THREE_JS} ${EAAE_ORBIT_JS})
target_sources(eaae_experiments PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/replay_page.cpp replay.cpp)
