add_library(continuum_agent_node agent_node.cpp px4_link.cpp)
target_include_directories(continuum_agent_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(continuum_agent_node PUBLIC continuum_agentlib continuum_node)
target_compile_options(continuum_agent_node PRIVATE ${CONTINUUM_WARNINGS})

add_executable(continuum-agent main.cpp)
target_link_libraries(continuum-agent PRIVATE continuum_agent_node CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(continuum-agent PRIVATE ${CONTINUUM_WARNINGS})
