# A project of its own that uses an installed eaae:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<eaae's prefix>
#   cmake --build build-consumer && build-consumer/eaae_consumer
cmake_minimum_required(VERSION 3.22)
project(eaae_consumer LANGUAGES CXX)

find_package(eaae 0.3 CONFIG REQUIRED)

add_executable(eaae_consumer main.cpp)
target_link_libraries(eaae_consumer PRIVATE eaae::eaae)
