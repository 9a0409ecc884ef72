# continuum_agentlib: the onboard flight stack (DDS-free).
add_library(continuum_agentlib
  src/flight_stack.cpp
  src/guard.cpp
  src/guidance.cpp
  src/link_channel.cpp
  src/mode_machine.cpp
  src/offboard.cpp
  src/state_sync.cpp
  src/supervisor.cpp)
target_include_directories(continuum_agentlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(continuum_agentlib PUBLIC continuum_core continuum_vehiclelib)
target_compile_options(continuum_agentlib PRIVATE ${CONTINUUM_WARNINGS})

# The DDS node continuum-agent lives in node/ when it exists.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
