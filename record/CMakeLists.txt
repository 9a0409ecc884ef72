# continuum_recordlib: what a recording or a live view carries (channel.hpp),
# the MCAP writer, the project's IDL as one omgidl schema, Foxglove's
# well-known JSON messages. DDS-free, on core alone, so all of it is unit-tested;
# the monitor's view of a flight on these channels is monitor::TeamView.

# The IDL with every #include inlined, regenerated whenever an .idl changes.
file(GLOB RECORD_IDL_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/*.idl)
set(RECORD_IDL_CPP ${CMAKE_CURRENT_BINARY_DIR}/gen/continuum_idl.cpp)
add_custom_command(
  OUTPUT ${RECORD_IDL_CPP}
  COMMAND ${CMAKE_COMMAND} -DIDL=${PROJECT_SOURCE_DIR}/idl/continuum.idl -DOUT=${RECORD_IDL_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
  DEPENDS ${RECORD_IDL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
  COMMENT "embedding idl/continuum.idl"
  VERBATIM)

add_library(continuum_recordlib
  src/mcap_records.cpp
  src/mcap_writer.cpp
  src/idl.cpp
  src/foxglove.cpp
  src/tee.cpp
  src/ws_protocol.cpp
  ${RECORD_IDL_CPP})
target_include_directories(continuum_recordlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(continuum_recordlib PUBLIC continuum_core
  nlohmann_json::nlohmann_json
  PRIVATE zstd::libzstd_shared)
target_compile_options(continuum_recordlib PRIVATE ${CONTINUUM_WARNINGS})
