eaae_module(estimation SOURCES wind_mass_filter.cpp energy_calibration.cpp pack_estimator.cpp DEPS eaae_dynamics)
