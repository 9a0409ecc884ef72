add_executable(continuum-sim main.cpp sim_node.cpp vehicle_links.cpp px4_links.cpp sim_faults.cpp
  fault_link.cpp)
target_link_libraries(continuum-sim PRIVATE continuum_simlib continuum_node CLI11::CLI11
                                            nlohmann_json::nlohmann_json)
target_compile_options(continuum-sim PRIVATE ${CONTINUUM_WARNINGS})
