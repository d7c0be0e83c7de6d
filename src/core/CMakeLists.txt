# The git commit is recorded in run outputs and benchmark contexts: version.cpp is rewritten
# (when it changes) at every build.
set(EAAE_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(eaae_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in
          -DOUTPUT=${EAAE_VERSION_CPP} -DPROJECT_VERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${EAAE_VERSION_CPP}
  COMMENT "" VERBATIM)
eaae_module(core
  SOURCES error.cpp params.cpp types.cpp random.cpp trajectory.cpp trajectory_csv.cpp parallel.cpp ${EAAE_VERSION_CPP}
  DEPS Eigen3::Eigen fmt::fmt)
add_dependencies(eaae_core eaae_version)
