# The Python module `eaae` (pybind11), built against Debian's python3 into build/python/:
# PYTHONPATH=build/python /usr/bin/python3 -c "import eaae".
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(eaae_python MODULE eaae_module.cpp)
set_target_properties(eaae_python PROPERTIES OUTPUT_NAME eaae
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(eaae_python PRIVATE eaae_experiments eaae_io eaae_mission nlohmann_json::nlohmann_json fmt::fmt)
