eaae_module(exploration
  SOURCES clustering.cpp viewpoints.cpp policies.cpp policy_registry.cpp decision.cpp decision_tour.cpp tour.cpp team_assignment.cpp
  DEPS eaae_planning eaae_dynamics Threads::Threads)
