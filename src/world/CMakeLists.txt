eaae_module(world SOURCES world.cpp DEPS eaae_core)
