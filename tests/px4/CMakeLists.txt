# A reader built only from PX4's definitions (px4_offboard.idl), not from idl/:
# it sees the agents' offboard stream on PX4's own topics during a flight.
set(PX4_READER_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(PX4_READER_GEN ${PX4_READER_OUT}/px4_offboard.cxx ${PX4_READER_OUT}/px4_offboardPubSubTypes.cxx
                   ${PX4_READER_OUT}/px4_offboard.h ${PX4_READER_OUT}/px4_offboardPubSubTypes.h)
add_custom_command(
  OUTPUT ${PX4_READER_GEN}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PX4_READER_OUT}
  COMMAND ${FASTDDSGEN} -replace -d ${PX4_READER_OUT} ${CMAKE_CURRENT_SOURCE_DIR}/px4_offboard.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/px4_offboard.idl
  COMMENT "fastddsgen tests/px4/px4_offboard.idl"
  VERBATIM)
add_library(test_px4_reader_msgs STATIC ${PX4_READER_GEN})
target_include_directories(test_px4_reader_msgs SYSTEM PUBLIC ${PX4_READER_OUT})
target_link_libraries(test_px4_reader_msgs PUBLIC fastcdr fastrtps)
target_compile_options(test_px4_reader_msgs PRIVATE -w)
continuum_test(test_px4_reader SOURCES test_px4_reader.cpp ../e2e/run.cpp
  LIBS test_px4_reader_msgs nlohmann_json::nlohmann_json LABELS e2e SERIAL)
