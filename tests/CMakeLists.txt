include(GoogleTest)

# continuum_test(NAME SOURCES a.cpp b.cpp LIBS lib... LABELS unit [SERIAL] [FIXTURES f...])
# One gtest binary; every TEST becomes its own ctest entry with the labels (and
# the ctest fixtures it requires).
function(continuum_test name)
  cmake_parse_arguments(T "SERIAL" "" "SOURCES;LIBS;LABELS;FIXTURES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${CONTINUUM_WARNINGS})
  # Test binaries stay out of build/bin, which holds what users run.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    CONTINUUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CONTINUUM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  set(props LABELS "${T_LABELS}")
  if(T_SERIAL)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  if(T_FIXTURES)
    list(APPEND props FIXTURES_REQUIRED "${T_FIXTURES}")
  endif()
  gtest_discover_tests(${name} PROPERTIES ${props} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(sub layout core config vehicle simulator agent monitor record dds e2e px4 tools deploy faults security bench docker)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
