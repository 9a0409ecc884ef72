# continuum_dds: RAII over Fast DDS, QoS presets and topic names. Nodes only.
add_library(continuum_dds src/dds.cpp src/alive.cpp src/convert.cpp src/profile.cpp)
target_include_directories(continuum_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(continuum_dds PUBLIC continuum_msgs continuum_core fastrtps fastcdr)
target_compile_options(continuum_dds PRIVATE ${CONTINUUM_WARNINGS})

# continuum_dds_roles: the message conversions of the simulator, agent and
# monitor value types, so the nodes only move messages.
add_library(continuum_dds_roles src/convert_roles.cpp)
target_link_libraries(continuum_dds_roles PUBLIC continuum_dds continuum_simlib continuum_agentlib
                                                 continuum_monitorlib)
target_compile_options(continuum_dds_roles PRIVATE ${CONTINUUM_WARNINGS})
