# Faults and bad input (issue 5; docs/reliability.md).
# The programs run as processes on garbage: no DDS traffic, a few seconds.
continuum_test(test_cli_garbage SOURCES test_cli_garbage.cpp ../e2e/run.cpp
  LIBS continuum_core LABELS integration)
foreach(t continuum-plan continuum-sim continuum-agent continuum-monitor continuum-launch
          continuum-plot)
  if(TARGET ${t})
    add_dependencies(test_cli_garbage ${t})
  endif()
endforeach()
# Real agent and monitor processes fed over DDS by the test (it plays the
# simulator, teammates and launcher): end to end, so serial.
continuum_test(test_node_faults SOURCES test_node_faults.cpp
  LIBS continuum_dds continuum_launchlib nlohmann_json::nlohmann_json LABELS e2e SERIAL)
foreach(t continuum-agent continuum-monitor)
  if(TARGET ${t})
    add_dependencies(test_node_faults ${t})
  endif()
endforeach()
# DDS's own fault detection: deadlines and liveliness tokens (real agent
# processes for the kill), timing-sensitive, so serial.
continuum_test(test_dds_watch SOURCES test_dds_watch.cpp
  LIBS continuum_dds continuum_launchlib LABELS e2e SERIAL)
if(TARGET continuum-agent)
  add_dependencies(test_dds_watch continuum-agent)
endif()
# The whole team with faults injected (kill -9, lossy links).
continuum_test(test_team_faults SOURCES test_team_faults.cpp ../e2e/run.cpp
  LIBS nlohmann_json::nlohmann_json LABELS e2e SERIAL)
foreach(t continuum-launch continuum-sim continuum-agent continuum-monitor)
  if(TARGET ${t})
    add_dependencies(test_team_faults ${t})
  endif()
endforeach()
# Faults injected in simulated time (continuum-launch --fault), lockstep.
continuum_test(test_injected_faults SOURCES test_injected_faults.cpp ../e2e/run.cpp
  LIBS nlohmann_json::nlohmann_json LABELS e2e SERIAL)
foreach(t continuum-launch continuum-sim continuum-agent continuum-monitor)
  if(TARGET ${t})
    add_dependencies(test_injected_faults ${t})
  endif()
endforeach()
