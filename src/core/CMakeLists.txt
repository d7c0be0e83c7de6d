configure_file(version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
eaae_module(core
  SOURCES error.cpp types.cpp random.cpp trajectory.cpp trajectory_csv.cpp parallel.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  DEPS Eigen3::Eigen fmt::fmt)
