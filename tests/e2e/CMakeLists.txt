# End-to-end: the real processes over real DDS. Serial: real-time and
# lockstep runs starve each other on a 2-core machine.
continuum_test(test_e2e_single SOURCES test_single_flight.cpp run.cpp
  LIBS nlohmann_json::nlohmann_json LABELS e2e SERIAL)
continuum_test(test_e2e_five SOURCES test_five_flight.cpp run.cpp
  LIBS nlohmann_json::nlohmann_json LABELS e2e SERIAL)
continuum_test(test_e2e_designed SOURCES test_designed_flights.cpp run.cpp
  LIBS nlohmann_json::nlohmann_json LABELS e2e SERIAL)
continuum_test(test_e2e_teams SOURCES test_team_flights.cpp run.cpp
  LIBS nlohmann_json::nlohmann_json LABELS e2e SERIAL)
continuum_test(test_e2e_scale SOURCES test_scale.cpp run.cpp
  LIBS nlohmann_json::nlohmann_json LABELS scale SERIAL)
continuum_test(test_e2e_local_teams SOURCES test_local_teams.cpp run.cpp
  LIBS nlohmann_json::nlohmann_json LABELS e2e SERIAL)
continuum_test(test_e2e_px4 SOURCES test_px4_flights.cpp run.cpp
  LIBS nlohmann_json::nlohmann_json LABELS e2e SERIAL)
