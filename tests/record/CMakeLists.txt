continuum_test(test_record_mcap SOURCES test_mcap_records.cpp test_mcap_writer.cpp
  LIBS continuum_recordlib zstd::libzstd_shared LABELS unit)
continuum_test(test_record_channels SOURCES test_channels.cpp
  LIBS continuum_recordlib LABELS unit)
continuum_test(test_record_live SOURCES test_ws_protocol.cpp test_tee.cpp
  LIBS continuum_recordlib LABELS unit)

# The reference MCAP reader (npm: @mcap/core, Foxglove's decoders and schemas,
# tests/record/package.json) reads back what McapWriter wrote; installed by
# `make deps` (npm ci; check_recording.mjs fails, saying so, without them).
# Without Node these tests are not registered, and configuring says so.
add_executable(record_sample record_sample.cpp)
target_link_libraries(record_sample PRIVATE continuum_recordlib continuum_dds)
target_compile_options(record_sample PRIVATE ${CONTINUUM_WARNINGS})
set_target_properties(record_sample PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
find_program(CONTINUUM_NODE node)
if(CONTINUUM_NODE)
  set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_recording.mjs)
  set(out ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME Viz.ReferenceReaderReadsTheWritersFile
    COMMAND sh -c "'$<TARGET_FILE:record_sample>' '${out}/sample.mcap' && '${CONTINUUM_NODE}' '${check}' '${out}/sample.mcap' --states 1=120,2=120 --agents 1,2")
  add_test(NAME Viz.ReferenceReaderReadsAKilledWritersFile
    COMMAND sh -c "'$<TARGET_FILE:record_sample>' '${out}/killed.mcap' --kill-after 90; '${CONTINUUM_NODE}' '${check}' '${out}/killed.mcap' --truncated")
  set_tests_properties(Viz.ReferenceReaderReadsTheWritersFile Viz.ReferenceReaderReadsAKilledWritersFile
    PROPERTIES LABELS viz TIMEOUT 60)
  # Real flights: serial, like the e2e tests (tests/e2e).
  set(flight ${CMAKE_CURRENT_SOURCE_DIR}/recorded_flight.sh)
  add_test(NAME Viz.RecordedFiveAgentFlightReadsBackAndSurvivesAKill
    COMMAND sh ${flight} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} ${out}
            five_agent.yaml --layout --kill)
  add_test(NAME Viz.RecordedThreeDimensionalFlightReadsBack
    COMMAND sh ${flight} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} ${out}
            team8_3d.yaml)
  # A generated 40-agent team, flown as tests/e2e/test_scale.cpp flies large teams.
  add_test(NAME Viz.RecordedFortyAgentFlightReadsBack
    COMMAND sh ${flight} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} ${out}
            team40.yaml --generate 40)
  # The live view (continuum-launch --foxglove): a Foxglove client watches a
  # real-time flight while garbage arrives; a client that never reads leaves
  # a lockstep flight's figures as recorded. Each on its own port.
  set(live ${CMAKE_CURRENT_SOURCE_DIR}/live_flight.sh)
  add_test(NAME Viz.LiveFiveAgentFlightIsServedFromItsStartDespiteGarbage
    COMMAND sh ${live} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} ${out} 28765 realtime)
  add_test(NAME Viz.LiveClientThatNeverReadsChangesNoLockstepFigure
    COMMAND sh ${live} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} ${out} 28766 sleeper)
  set_tests_properties(Viz.RecordedFiveAgentFlightReadsBackAndSurvivesAKill
    Viz.RecordedThreeDimensionalFlightReadsBack Viz.RecordedFortyAgentFlightReadsBack
    Viz.LiveFiveAgentFlightIsServedFromItsStartDespiteGarbage
    Viz.LiveClientThatNeverReadsChangesNoLockstepFigure
    PROPERTIES LABELS viz RUN_SERIAL TRUE TIMEOUT 600)
else()
  message(STATUS "viz tests: not registered (no node: make deps)")
endif()
