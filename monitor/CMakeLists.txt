# continuum_monitorlib: the four constraints, the judge, the log and the
# reports, and the flight as Foxglove channels (team_view.hpp); DDS-free so
# that all of it is unit-tested.
add_library(continuum_monitorlib
  src/constraints.cpp
  src/evaluator.cpp
  src/judge.cpp
  src/assembler.cpp
  src/csv_log.cpp
  src/report.cpp
  src/live_view.cpp
  src/session.cpp
  src/run_pacer.cpp
  src/team_view.cpp)
target_include_directories(continuum_monitorlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(continuum_monitorlib PUBLIC continuum_core continuum_recordlib
                                                   nlohmann_json::nlohmann_json)
target_compile_options(continuum_monitorlib PRIVATE ${CONTINUUM_WARNINGS})

# continuum-monitor: the DDS node around the library.
add_executable(continuum-monitor node/main.cpp node/monitor_node.cpp node/monitor_run.cpp
  node/recording.cpp node/foxglove_server.cpp)
# Boost.Asio/Beast (libboost-dev, header-only) for the live view's sockets.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
target_link_libraries(continuum-monitor PRIVATE Boost::boost Threads::Threads)
target_link_libraries(continuum-monitor PRIVATE continuum_monitorlib continuum_node
  continuum_recordlib)
target_compile_options(continuum-monitor PRIVATE ${CONTINUUM_WARNINGS})
