eaae_module(mapping
  SOURCES grid.cpp change_log.cpp occupancy_map.cpp native_map.cpp log_odds_codes.cpp octomap_map.cpp frontiers.cpp esdf.cpp
          explorable.cpp
  DEPS eaae_core octomap)
