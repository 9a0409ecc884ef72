cmake_minimum_required(VERSION 3.25)
project(continuum VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Our own code is warning-clean; generated fastddsgen code gets its own (lax) flags.
set(CONTINUUM_WARNINGS -Wall -Wextra -Wpedantic)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
# DDS Security: certificates and signed documents (OpenSSL), their XML (TinyXML-2).
find_package(OpenSSL REQUIRED)
find_package(tinyxml2 REQUIRED)
# MCAP recordings' chunk compression (record/).
find_package(zstd REQUIRED CONFIG)
find_package(benchmark QUIET)

enable_testing()

add_subdirectory(core)
add_subdirectory(idl)
add_subdirectory(dds)
add_subdirectory(vehicle)
add_subdirectory(simulator)
add_subdirectory(agent)
add_subdirectory(monitor)
add_subdirectory(node)
add_subdirectory(record)
add_subdirectory(tools)
# The Python module (python/, docs/python.md).
add_subdirectory(python)
add_subdirectory(bench)
add_subdirectory(tests)

# The config loader's libFuzzer target (fuzz/): needs clang with libFuzzer.
# AUTO builds it when clang++ can link -fsanitize=fuzzer; ON requires it.
set(CONTINUUM_FUZZ AUTO CACHE STRING "build the config fuzzer (AUTO, ON, OFF)")
set(CONTINUUM_FUZZ_SECONDS 20 CACHE STRING "wall time of the fuzz test in ctest (s)")
if(NOT CONTINUUM_FUZZ STREQUAL "OFF")
  find_program(CONTINUUM_CLANGXX NAMES clang++ clang++-14)
  set(fuzz_ok FALSE)
  if(CONTINUUM_CLANGXX)
    set(probe ${CMAKE_BINARY_DIR}/fuzz_probe)
    file(WRITE ${probe}.cpp
      "#include <cstddef>\n#include <cstdint>\n"
      "extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
    execute_process(COMMAND ${CONTINUUM_CLANGXX} -fsanitize=fuzzer,address ${probe}.cpp -o ${probe}
                    RESULT_VARIABLE probe_rc OUTPUT_QUIET ERROR_QUIET)
    if(probe_rc EQUAL 0)
      set(fuzz_ok TRUE)
    endif()
  endif()
  if(fuzz_ok)
    message(STATUS "config fuzzer: building with ${CONTINUUM_CLANGXX}")
    include(ExternalProject)
    ExternalProject_Add(fuzz_config_project
      SOURCE_DIR ${PROJECT_SOURCE_DIR}/fuzz
      BINARY_DIR ${CMAKE_BINARY_DIR}/fuzz
      CMAKE_ARGS -DCMAKE_CXX_COMPILER=${CONTINUUM_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
      INSTALL_COMMAND ""
      BUILD_ALWAYS TRUE)
    # The fuzzer writes what it finds into the first directory; the seeds are
    # every shipped config and every known-bad one.
    add_test(NAME fuzz_config_loader
      COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
        ${CMAKE_BINARY_DIR}/fuzz/fuzz_config -max_total_time=${CONTINUUM_FUZZ_SECONDS}
        -print_final_stats=1 -timeout=10 -rss_limit_mb=1024
        -artifact_prefix=${CMAKE_BINARY_DIR}/fuzz/
        ${CMAKE_BINARY_DIR}/fuzz/corpus ${PROJECT_SOURCE_DIR}/config
        ${PROJECT_SOURCE_DIR}/tests/config/bad)
    set_tests_properties(fuzz_config_loader PROPERTIES LABELS fuzz
      FIXTURES_REQUIRED fuzz_corpus TIMEOUT 120)
    add_test(NAME fuzz_corpus_dir COMMAND ${CMAKE_COMMAND} -E make_directory
      ${CMAKE_BINARY_DIR}/fuzz/corpus)
    set_tests_properties(fuzz_corpus_dir PROPERTIES FIXTURES_SETUP fuzz_corpus LABELS fuzz)
  elseif(CONTINUUM_FUZZ STREQUAL "ON")
    message(FATAL_ERROR "CONTINUUM_FUZZ=ON but no clang++ that links -fsanitize=fuzzer "
                        "(Debian: apt-get install clang libclang-rt-14-dev)")
  else()
    message(STATUS "config fuzzer: not built (no clang++ with libFuzzer)")
  endif()
endif()
