# continuum-launch: the team launcher. Process management and every rule of
# the launcher (startup, mission wait, exit status) live in a DDS-free library
# so that tests can drive them with plain shell children and fabricated times.
add_library(continuum_launchlib process.cpp launcher.cpp startup.cpp mission.cpp discovery.cpp)
target_include_directories(continuum_launchlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Header-only use of the identity names (continuum/dds/grants.hpp); no Fast DDS.
target_include_directories(continuum_launchlib PRIVATE ${PROJECT_SOURCE_DIR}/dds/include)
target_link_libraries(continuum_launchlib PUBLIC continuum_core nlohmann_json::nlohmann_json
                      PRIVATE CLI11::CLI11)
target_compile_options(continuum_launchlib PRIVATE ${CONTINUUM_WARNINGS})
target_compile_definitions(continuum_launchlib PRIVATE
  CONTINUUM_DEFAULT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# The launcher's DDS side: its checks before anything starts, the mission
# sender and the run of a team.
add_library(continuum_launchnode preflight.cpp mission_sender.cpp team_run.cpp team_flight.cpp
                                 fault_injector.cpp
                                 launch_team.cpp)
target_link_libraries(continuum_launchnode PUBLIC continuum_launchlib continuum_dds
                      PRIVATE continuum_pkilib continuum_recordlib)
target_compile_options(continuum_launchnode PRIVATE ${CONTINUUM_WARNINGS})

add_executable(continuum-launch main.cpp)
target_link_libraries(continuum-launch PRIVATE continuum_launchnode)
target_compile_options(continuum-launch PRIVATE ${CONTINUUM_WARNINGS})
