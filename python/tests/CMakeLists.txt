# The module's tests: pytest (Debian's python3-pytest) on the built package,
# label python. test_team flies nothing; the flights are RUN_SERIAL, each
# on a free DDS domain that the launcher locks, as tests/e2e's are.
set(continuum_py_env PYTHONPATH=${CMAKE_BINARY_DIR}/python
    CONTINUUM_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
function(continuum_pytest name file)
  cmake_parse_arguments(T "SERIAL" "TIMEOUT" "FILTER" ${ARGN})
  set(args ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  if(T_FILTER)
    list(APPEND args -k "${T_FILTER}")
  endif()
  add_test(NAME ${name} COMMAND ${args} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS python ENVIRONMENT "${continuum_py_env}"
                       TIMEOUT ${T_TIMEOUT})
  if(T_SERIAL)
    set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
  endif()
endfunction()

continuum_pytest(Python.Team test_team.py TIMEOUT 120)
continuum_pytest(Python.FlyEqualsContinuumLaunch test_fly.py FILTER paper SERIAL TIMEOUT 300)
continuum_pytest(Python.TeamThatCannotStart test_fly.py FILTER cannot_start SERIAL TIMEOUT 120)
continuum_pytest(Python.KeyboardInterruptTearsDown test_fly.py FILTER interrupt SERIAL TIMEOUT 120)
continuum_pytest(Python.SweepExample test_examples.py SERIAL TIMEOUT 300)
continuum_pytest(Python.LaunchIteratesAndStops test_fly.py FILTER launch_iterates SERIAL
                 TIMEOUT 120)
