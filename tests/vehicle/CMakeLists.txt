foreach(t test_mixer test_attitude_controller test_position_controller test_estimator
    test_px4_surface)
  continuum_test(${t} SOURCES ${t}.cpp LIBS continuum_vehiclelib LABELS unit)
endforeach()
# The autopilot flies a simulated vehicle.
continuum_test(test_autopilot SOURCES test_autopilot.cpp LIBS continuum_simlib LABELS unit)
