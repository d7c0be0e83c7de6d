find_package(embree 3 REQUIRED)
eaae_module(world SOURCES world.cpp triangle_scene.cpp DEPS eaae_core PRIVATE_DEPS embree fmt::fmt)
