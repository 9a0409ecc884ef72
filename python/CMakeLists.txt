# The Python module `continuum` (docs/python.md): pybind11 bindings of the
# libraries (core, the plan check, the launcher) in the extension
# continuum._continuum, and a small pure-Python part (read_log, the result
# classes, the exceptions) copied beside it. After the build,
# PYTHONPATH=build/python python3 -c 'import continuum' works from the
# project's root; `cmake --install build --component python` puts the package
# into Debian's dist-packages.
# Debian's interpreter, whose numpy and pytest make deps installs.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.10 REQUIRED CONFIG)

# The extension is a shared object: the static libraries it links are built
# position-independent (their programs do not mind).
set_target_properties(continuum_core continuum_msgs continuum_dds continuum_pkilib
  continuum_launchlib continuum_launchnode continuum_planlib continuum_recordlib
  PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(CONTINUUM_PY_DIR ${CMAKE_BINARY_DIR}/python/continuum)
pybind11_add_module(continuum_python MODULE src/module.cpp src/team.cpp src/flight.cpp
  src/mcap.cpp)
set_target_properties(continuum_python PROPERTIES OUTPUT_NAME _continuum
  LIBRARY_OUTPUT_DIRECTORY ${CONTINUUM_PY_DIR})
target_link_libraries(continuum_python PRIVATE continuum_planlib continuum_launchnode continuum_core
  zstd::libzstd_shared)
target_compile_options(continuum_python PRIVATE ${CONTINUUM_WARNINGS})
# Where the module finds the programs a flight starts and the shipped configs
# without setup; $CONTINUUM_BIN_DIR and $CONTINUUM_CONFIG_DIR override them.
target_compile_definitions(continuum_python PRIVATE
  CONTINUUM_PY_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  CONTINUUM_PY_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  CONTINUUM_PY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The pure-Python part, copied on every build so that edits show up.
file(GLOB CONTINUUM_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/continuum/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/continuum/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/continuum/py.typed)
add_custom_target(continuum_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CONTINUUM_PY_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CONTINUUM_PY_SOURCES} ${CONTINUUM_PY_DIR}
  DEPENDS ${CONTINUUM_PY_SOURCES}
  COMMENT "continuum Python package in ${CONTINUUM_PY_DIR}")
add_dependencies(continuum_python continuum_python_files)

# Debian's dist-packages (python3 -c 'import sysconfig; print(sysconfig.get_path("platlib",
# "deb_system"))'), or CONTINUUM_PYTHON_INSTALL_DIR.
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import sysconfig; print(sysconfig.get_path('platlib', 'deb_system') if 'deb_system' in sysconfig.get_scheme_names() else sysconfig.get_path('platlib'))"
  OUTPUT_VARIABLE continuum_py_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
set(CONTINUUM_PYTHON_INSTALL_DIR ${continuum_py_platlib} CACHE PATH
    "where `cmake --install --component python` puts the continuum package")
install(TARGETS continuum_python LIBRARY DESTINATION ${CONTINUUM_PYTHON_INSTALL_DIR}/continuum
        COMPONENT python EXCLUDE_FROM_ALL)
install(FILES ${CONTINUUM_PY_SOURCES} DESTINATION ${CONTINUUM_PYTHON_INSTALL_DIR}/continuum
        COMPONENT python EXCLUDE_FROM_ALL)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
