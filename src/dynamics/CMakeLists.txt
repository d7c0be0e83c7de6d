eaae_module(dynamics
  SOURCES quadrotor_params.cpp models.cpp controller.cpp energy_estimator.cpp battery.cpp cells.cpp
          turbulence.cpp wind.cpp power_meter.cpp rotor_aero.cpp imu.cpp
          state_estimate.cpp
  DEPS eaae_core)
