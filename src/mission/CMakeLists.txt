eaae_module(mission SOURCES mission.cpp mission_steps.cpp mission_battery.cpp battery_budget.cpp DEPS eaae_exploration eaae_sensing eaae_world)
