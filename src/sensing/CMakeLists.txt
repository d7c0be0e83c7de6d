eaae_module(sensing SOURCES depth_camera.cpp DEPS eaae_world)
