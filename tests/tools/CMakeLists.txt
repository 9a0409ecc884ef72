# continuum-launch: process management (unit, plain shell children) and the
# launcher itself with fake team processes (unit) or the real team (e2e).
continuum_test(test_launch_process SOURCES test_process.cpp LIBS continuum_launchlib LABELS unit)
# The startup progress rule with fabricated states and times.
continuum_test(test_launch_startup SOURCES test_startup.cpp LIBS continuum_launchlib LABELS unit)
# The launcher's choice of discovery from the team's size and the command line.
continuum_test(test_launch_discovery SOURCES test_discovery_choice.cpp LIBS continuum_launchlib
  LABELS unit)
# The mission wait, the run's waits, the landing timeout and the output paths.
continuum_test(test_launch_rules SOURCES test_launch_rules.cpp LIBS continuum_launchlib LABELS unit)
# The launcher binary with tests/tools/fake_team.sh standing in for the team:
# no real team, but each test runs the launcher (and a DDS participant) for
# 0.1-0.7 s, over the unit budget, hence its own label.
continuum_test(test_launcher SOURCES test_launcher.cpp
  LIBS continuum_launchlib continuum_dds LABELS integration)
add_dependencies(test_launcher continuum-launch)
# The launcher around the real team (real programs, real DDS).
continuum_test(test_launch_e2e SOURCES test_launch_e2e.cpp
  LIBS continuum_launchlib LABELS e2e SERIAL)
add_dependencies(test_launch_e2e continuum-launch)
foreach(t continuum-sim continuum-agent continuum-monitor)
  if(TARGET ${t})
    add_dependencies(test_launch_e2e ${t})
  endif()
endforeach()
