# Deployment (docs/deploy.md): the compose files continuum-launch writes, checked
# with docker-compose (no Docker engine needed), and the launcher's --netns /
# --discovery-server input checks; then the paper's five-agent flight with every
# process in its own network namespace (root only; skips otherwise).
continuum_test(test_deploy_compose SOURCES test_compose.cpp ../e2e/run.cpp
  LIBS yaml-cpp nlohmann_json::nlohmann_json LABELS integration)
add_dependencies(test_deploy_compose continuum-launch)
continuum_test(test_deploy_multihost SOURCES test_multihost.cpp netns.cpp ../e2e/run.cpp
  LIBS continuum_launchlib nlohmann_json::nlohmann_json LABELS multihost SERIAL)
foreach(t continuum-launch continuum-sim continuum-agent continuum-monitor continuum-netns)
  if(TARGET ${t})
    add_dependencies(test_deploy_multihost ${t})
  endif()
endforeach()
continuum_test(test_deploy_matched SOURCES test_matched.cpp ../e2e/run.cpp
  LIBS continuum_launchlib nlohmann_json::nlohmann_json LABELS integration)
foreach(t continuum-sim continuum-agent continuum-monitor)
  if(TARGET ${t})
    add_dependencies(test_deploy_matched ${t})
    add_dependencies(test_deploy_compose ${t})
  endif()
endforeach()
continuum_test(test_deploy_commands SOURCES test_commands.cpp LIBS continuum_launchlib LABELS unit)
continuum_test(test_deploy_discovery SOURCES test_discovery_localhost.cpp ../e2e/run.cpp
  LIBS nlohmann_json::nlohmann_json LABELS e2e SERIAL)
foreach(t continuum-launch continuum-sim continuum-agent continuum-monitor)
  if(TARGET ${t})
    add_dependencies(test_deploy_discovery ${t})
  endif()
endforeach()
# 100 agents on four namespace "hosts" with no discovery flag (root only).
# Label scale-netns, outside `make test`, which keeps to the suite's time
# budget: `ctest -L scale-netns` runs it (docs/deploy.md).
continuum_test(test_deploy_scale_netns SOURCES test_scale_netns.cpp netns.cpp ../e2e/run.cpp
  LIBS continuum_launchlib nlohmann_json::nlohmann_json LABELS scale-netns SERIAL)
foreach(t continuum-launch continuum-sim continuum-agent continuum-monitor continuum-netns
          continuum-team)
  if(TARGET ${t})
    add_dependencies(test_deploy_scale_netns ${t})
  endif()
endforeach()
