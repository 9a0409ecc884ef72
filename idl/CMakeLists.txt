# Type support generated at build time; never committed.
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(IDL_SRC ${CMAKE_CURRENT_SOURCE_DIR}/continuum.idl)
set(IDL_GEN ${IDL_OUT}/continuum.cxx ${IDL_OUT}/continuumPubSubTypes.cxx
            ${IDL_OUT}/continuum.h ${IDL_OUT}/continuumPubSubTypes.h)
add_custom_command(
  OUTPUT ${IDL_GEN}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${IDL_OUT}
  COMMAND ${FASTDDSGEN} -replace -d ${IDL_OUT} ${IDL_SRC}
  DEPENDS ${IDL_SRC}
  COMMENT "fastddsgen continuum.idl"
  VERBATIM)
add_library(continuum_msgs ${IDL_GEN})
target_include_directories(continuum_msgs SYSTEM PUBLIC ${IDL_OUT})
target_link_libraries(continuum_msgs PUBLIC fastcdr fastrtps)
# Generated code is not ours to fix; keep it quiet.
target_compile_options(continuum_msgs PRIVATE -w)

# PX4's message layouts (idl/px4/, vehicle.px4.messages), one outer module each.
set(PX4_GEN)
foreach(v v1_14 v1_15 v1_16)
  set(gen ${IDL_OUT}/px4/${v}.cxx ${IDL_OUT}/px4/${v}PubSubTypes.cxx
          ${IDL_OUT}/px4/${v}.h ${IDL_OUT}/px4/${v}PubSubTypes.h)
  add_custom_command(
    OUTPUT ${gen}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${IDL_OUT}/px4
    COMMAND ${FASTDDSGEN} -replace -d ${IDL_OUT}/px4 ${CMAKE_CURRENT_SOURCE_DIR}/px4/${v}.idl
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/px4/${v}.idl
    COMMENT "fastddsgen px4/${v}.idl"
    VERBATIM)
  list(APPEND PX4_GEN ${gen})
endforeach()
add_library(continuum_px4_msgs ${PX4_GEN})
target_include_directories(continuum_px4_msgs SYSTEM PUBLIC ${IDL_OUT})
target_link_libraries(continuum_px4_msgs PUBLIC fastcdr fastrtps)
target_compile_options(continuum_px4_msgs PRIVATE -w)
