# continuum-team: writes generated N-agent team configurations (core/team_generator).
add_executable(continuum-team main.cpp)
target_link_libraries(continuum-team PRIVATE continuum_core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(continuum-team PRIVATE ${CONTINUUM_WARNINGS})
