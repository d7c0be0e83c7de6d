# The plotting script is compiled in, so the binary draws figures wherever it is copied.
file(READ ${CMAKE_SOURCE_DIR}/scripts/eaae_plots.py EAAE_PLOT_SCRIPT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scripts/eaae_plots.py)
configure_file(plot_script.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/plot_script.cpp @ONLY)

eaae_module(experiments
  SOURCES results.cpp process.cpp plots.cpp batch.cpp report.cpp paper_results.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/plot_script.cpp
  DEPS eaae_mission eaae_io nlohmann_json::nlohmann_json fmt::fmt)
