# continuum_vehiclelib: what flies one vehicle (estimator, cascaded position
# and attitude controllers, mixer, autopilot), DDS-free. The agent's flight
# stack flies it on a companion computer; the simulator flies it beside the
# physics for the setpoint interface, as an autopilot board would.
add_library(continuum_vehiclelib
  src/attitude_controller.cpp
  src/autopilot.cpp
  src/estimator.cpp
  src/mixer.cpp
  src/position_controller.cpp
  src/px4_surface.cpp)
target_include_directories(continuum_vehiclelib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(continuum_vehiclelib PUBLIC continuum_core)
target_compile_options(continuum_vehiclelib PRIVATE ${CONTINUUM_WARNINGS})
