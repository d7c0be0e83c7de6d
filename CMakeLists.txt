cmake_minimum_required(VERSION 3.22)
project(eaae VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(EAAE_BUILD_TESTS "Build the tests" ON)
option(EAAE_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(EAAE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Werror)
if(EAAE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The git commit is recorded in run outputs and benchmark contexts.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE EAAE_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT EAAE_GIT_COMMIT)
  set(EAAE_GIT_COMMIT "unknown")
endif()

# eaae_module(NAME SOURCES ... DEPS ...): one library target per module, public headers in include/.
function(eaae_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(eaae_${name} ${M_SOURCES})
  target_include_directories(eaae_${name} PUBLIC ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(eaae_${name} PUBLIC ${M_DEPS})
endfunction()

add_subdirectory(src)
add_subdirectory(apps)
if(EAAE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EAAE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
