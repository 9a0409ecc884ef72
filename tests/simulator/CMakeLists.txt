foreach(t test_sim_rigid_body test_sim_motor test_sim_ground test_sim_sensors test_sim_world test_sim_params test_sim_esc
    test_sim_lockstep_round test_sim_lost_vehicle test_sim_px4_vehicle)
  continuum_test(${t} SOURCES ${t}.cpp LIBS continuum_simlib LABELS unit)
endforeach()
