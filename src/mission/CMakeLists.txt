eaae_module(mission SOURCES mission.cpp DEPS eaae_exploration eaae_sensing eaae_world)
