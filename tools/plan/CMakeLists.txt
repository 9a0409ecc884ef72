# continuum-plan: checks a team configuration against Theorem 1 before flight.
# The check's report and the design's lives in a library that the CLI and the
# Python module (python/) share.
add_library(continuum_planlib plan_check.cpp)
target_include_directories(continuum_planlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(continuum_planlib PUBLIC continuum_core nlohmann_json::nlohmann_json)
target_compile_options(continuum_planlib PRIVATE ${CONTINUUM_WARNINGS})
set_target_properties(continuum_planlib PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(continuum-plan main.cpp)
target_link_libraries(continuum-plan PRIVATE continuum_planlib CLI11::CLI11)
target_compile_options(continuum-plan PRIVATE ${CONTINUUM_WARNINGS})
