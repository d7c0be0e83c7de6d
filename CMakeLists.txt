cmake_minimum_required(VERSION 3.22)
project(eaae VERSION 0.3.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# A parent project (add_subdirectory, FetchContent) keeps its own build type and output layout.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(EAAE_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(EAAE_BUILD_BENCHMARKS "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(EAAE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EAAE_FUZZ "Build the libFuzzer targets (clang; implies the sanitizers)" OFF)
option(EAAE_BUILD_PYTHON "Build the Python module (pybind11) into build/python" ${PROJECT_IS_TOP_LEVEL})
# Warnings are errors in our own builds and CI, never forced on a project that includes eaae.
option(EAAE_WERROR "Treat compiler warnings as errors" ${PROJECT_IS_TOP_LEVEL})
option(EAAE_INSTALL "Install rules, the CMake package and CPack" ${PROJECT_IS_TOP_LEVEL})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
# libLBFGS (Debian's liblbfgs-dev) ships no CMake file.
find_library(LBFGS_LIBRARY NAMES lbfgs REQUIRED)
find_path(LBFGS_INCLUDE_DIR lbfgs.h REQUIRED)
add_library(lbfgs::lbfgs UNKNOWN IMPORTED)
set_target_properties(lbfgs::lbfgs PROPERTIES IMPORTED_LOCATION ${LBFGS_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${LBFGS_INCLUDE_DIR})

if(EAAE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EAAE_FUZZ needs clang++ (libFuzzer)")
  endif()
  set(EAAE_SANITIZE ON)
endif()
if(EAAE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# eaae_module(NAME SOURCES ... DEPS ...): one library target per module, public headers in include/.
# Exported and aliased as eaae::NAME, so a parent project spells it as an installed consumer does.
function(eaae_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(eaae_${name} ${M_SOURCES})
  add_library(eaae::${name} ALIAS eaae_${name})
  set_target_properties(eaae_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(eaae_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:include>)
  target_compile_features(eaae_${name} PUBLIC cxx_std_20)
  target_link_libraries(eaae_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  set_property(GLOBAL APPEND PROPERTY EAAE_MODULES ${name})
endfunction()

# The warnings as PRIVATE options of every target this tree defines (libraries, CLI, tests,
# bench, fuzz, Python module), so none reaches a parent project's targets.
function(eaae_warnings dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    if(NOT type STREQUAL "INTERFACE_LIBRARY" AND NOT type STREQUAL "UTILITY")
      target_compile_options(${t} PRIVATE -Wall -Wextra $<$<BOOL:${EAAE_WERROR}>:-Werror>)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d ${subdirs})
    eaae_warnings(${d})
  endforeach()
endfunction()

# The library's static archives also go into the Python module, a shared object.
if(EAAE_BUILD_PYTHON AND NOT EAAE_SANITIZE)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
add_subdirectory(src)
# eaae::eaae: every module.
add_library(eaae_all INTERFACE)
add_library(eaae::eaae ALIAS eaae_all)
set_target_properties(eaae_all PROPERTIES EXPORT_NAME eaae)
get_property(EAAE_MODULES GLOBAL PROPERTY EAAE_MODULES)
foreach(m ${EAAE_MODULES})
  target_link_libraries(eaae_all INTERFACE eaae_${m})
endforeach()
add_subdirectory(apps)
if(EAAE_BUILD_PYTHON AND NOT EAAE_SANITIZE)
  add_subdirectory(python)
endif()
# The fuzz entries library is also what the tests replay the corpora through.
if(EAAE_BUILD_TESTS OR EAAE_FUZZ)
  add_subdirectory(fuzz)
endif()
# libFuzzer's coverage (edges and comparisons) on the parsers alone: the fuzz targets are guided
# through them, and the unit tests built in the same tree run the planners and maps uninstrumented
# (the comparisons' tracing makes them about three times slower).
if(EAAE_FUZZ)
  foreach(t eaae_io eaae_experiments eaae_fuzz_entries)
    target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
  set_property(SOURCE src/core/trajectory_csv.cpp TARGET_DIRECTORY eaae_core APPEND
               PROPERTY COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
if(EAAE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EAAE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
eaae_warnings(${PROJECT_SOURCE_DIR})
if(EAAE_INSTALL)
  include(cmake/install.cmake)
endif()
