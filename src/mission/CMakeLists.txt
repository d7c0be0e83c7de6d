eaae_module(mission SOURCES mission.cpp mission_steps.cpp sortie_battery.cpp battery_budget.cpp team.cpp DEPS eaae_exploration eaae_estimation eaae_sensing eaae_world)
