foreach(t test_mode_machine test_guidance test_control_params test_link_channel test_guard
          test_state_sync test_supervisor test_flight_stack test_offboard)
  continuum_test(${t} SOURCES ${t}.cpp LIBS continuum_agentlib LABELS unit)
endforeach()
# Closed loop against the simulator (bench/closed_loop's harness links the simulator).
foreach(t test_closed_loop_single test_closed_loop_team test_mocap_loss)
  continuum_test(${t} SOURCES ${t}.cpp LIBS continuum_agent_eval LABELS unit)
endforeach()
