# continuum_node: what the node executables (continuum-agent, continuum-sim,
# continuum-monitor) share: the conversions between messages and the role
# libraries' value types, and the preamble every node main runs.
add_library(continuum_node src/bounded.cpp src/convert_roles.cpp src/preamble.cpp)
target_include_directories(continuum_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(continuum_node PUBLIC continuum_dds continuum_vehiclelib continuum_simlib
                                            continuum_agentlib continuum_monitorlib CLI11::CLI11)
target_compile_options(continuum_node PRIVATE ${CONTINUUM_WARNINGS})
