# continuum-netns: a shell script (iproute2), copied into the build's bin
# directory like continuum-plot; the multihost tests and docs/deploy.md use it.
set(NETNS_SRC ${CMAKE_CURRENT_SOURCE_DIR}/continuum-netns)
set(NETNS_OUT ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/continuum-netns)
add_custom_command(
  OUTPUT ${NETNS_OUT}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
  COMMAND ${CMAKE_COMMAND} -E copy ${NETNS_SRC} ${NETNS_OUT}
  COMMAND chmod 755 ${NETNS_OUT}
  DEPENDS ${NETNS_SRC}
  COMMENT "continuum-netns"
  VERBATIM)
add_custom_target(continuum-netns ALL DEPENDS ${NETNS_OUT})
