find_package(assimp REQUIRED)
find_package(sdformat12 REQUIRED)
# Embed worlds/*.yaml as string literals.
file(GLOB world_files ${PROJECT_SOURCE_DIR}/worlds/*.yaml)
list(SORT world_files)
set(EAAE_BUILTIN_WORLDS "")
foreach(f ${world_files})
  get_filename_component(n ${f} NAME_WE)
  file(READ ${f} content)
  string(APPEND EAAE_BUILTIN_WORLDS "      {\"${n}\", R\"eaae_world(${content})eaae_world\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
endforeach()
configure_file(builtin_worlds.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_worlds.cpp @ONLY)

eaae_module(io
  SOURCES yaml_reader.cpp quadrotor_yaml.cpp world_io.cpp pcd.cpp map_io.cpp config_yaml.cpp mesh_io.cpp mesh_formats.cpp
          mesh_assimp.cpp sdf_world.cpp mcap.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/builtin_worlds.cpp
  DEPS eaae_core eaae_dynamics eaae_world eaae_mapping eaae_mission yaml-cpp
  PRIVATE_DEPS assimp::assimp sdformat12::sdformat12)
# libsdformat's headers instantiate std::regex, on which GCC 12 reports false
# -Wmaybe-uninitialized in sanitizer builds; clang has no such flag (and -Werror refuses it).
set_source_files_properties(sdf_world.cpp PROPERTIES COMPILE_OPTIONS
                            $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
# MCAP's CRC-32 is zlib's (Debian's zlib1g-dev, which assimp needs too).
find_package(ZLIB REQUIRED)
target_link_libraries(eaae_io PRIVATE ZLIB::ZLIB)
# MCAP chunks are zstd-compressed when Debian's libzstd-dev is there, uncompressed otherwise.
find_path(EAAE_ZSTD_INCLUDE zstd.h)
find_library(EAAE_ZSTD_LIBRARY zstd)
if(EAAE_ZSTD_INCLUDE AND EAAE_ZSTD_LIBRARY)
  target_link_libraries(eaae_io PRIVATE ${EAAE_ZSTD_LIBRARY})
  # zstd.h is in a system include directory (naming it again would break #include_next).
  set_source_files_properties(mcap.cpp PROPERTIES COMPILE_DEFINITIONS EAAE_HAVE_ZSTD=1)
else()
  message(STATUS "eaae: libzstd not found; MCAP files are written uncompressed")
endif()
