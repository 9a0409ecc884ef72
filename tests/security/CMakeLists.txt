# DDS Security (docs/security.md): the PKI and the checks (no DDS), then the
# secured team end to end over real DDS (serial: real-time and lockstep runs
# starve each other on a 2-core machine). Every test here also has the label
# `security` (ctest -L security), the directory's.
set_property(DIRECTORY PROPERTY LABELS security)
continuum_test(test_security_pki SOURCES test_pki.cpp ../e2e/run.cpp
  LIBS continuum_pkilib continuum_launchlib yaml-cpp nlohmann_json::nlohmann_json
  LABELS integration)
add_dependencies(test_security_pki continuum-launch)
add_dependencies(test_security_pki continuum-pki)
target_include_directories(test_security_pki PRIVATE ${PROJECT_SOURCE_DIR}/tools/launch)
continuum_test(test_security_team SOURCES test_secure_team.cpp ../e2e/run.cpp
  LIBS continuum_pkilib continuum_launchlib continuum_dds nlohmann_json::nlohmann_json
  LABELS e2e SERIAL)
foreach(t continuum-launch continuum-sim continuum-agent continuum-monitor)
  if(TARGET ${t})
    add_dependencies(test_security_team ${t})
  endif()
endforeach()
