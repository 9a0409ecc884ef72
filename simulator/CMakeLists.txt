# continuum_simlib: quadrotor physics and sensor simulation (DDS-free).
add_library(continuum_simlib
  src/autopilots.cpp
  src/esc_watchdog.cpp
  src/ground.cpp
  src/imu.cpp
  src/lockstep_round.cpp
  src/lost_vehicle.cpp
  src/mocap.cpp
  src/px4_vehicle.cpp
  src/motor.cpp
  src/random.cpp
  src/rigid_body.cpp
  src/vehicle_contact.cpp
  src/wind.cpp
  src/world.cpp)
target_include_directories(continuum_simlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The setpoint interface's autopilots are the vehicle library's, as on a real vehicle.
target_link_libraries(continuum_simlib PUBLIC continuum_core continuum_vehiclelib)
target_compile_options(continuum_simlib PRIVATE ${CONTINUUM_WARNINGS})

# The DDS node (continuum-sim) lives in node/ and is added when present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
