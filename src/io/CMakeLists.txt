eaae_module(io
  SOURCES yaml_reader.cpp quadrotor_yaml.cpp
  DEPS eaae_core eaae_dynamics yaml-cpp)
