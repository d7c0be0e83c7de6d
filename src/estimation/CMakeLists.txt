eaae_module(estimation SOURCES wind_mass_filter.cpp energy_calibration.cpp pack_estimator.cpp wind_map.cpp
            tracking_margin.cpp DEPS eaae_dynamics)
