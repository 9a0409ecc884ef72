# libFuzzer target for the YAML config loader. A project of its own because it
# must be compiled by clang with -fsanitize=fuzzer,address: the top-level build
# (normally g++) configures it through ExternalProject when clang can
# (CONTINUUM_FUZZ, see the top-level CMakeLists.txt). continuum_core's sources
# are compiled again here, instrumented, so the fuzzer sees their coverage.
cmake_minimum_required(VERSION 3.25)
project(continuum_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

set(CORE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../core)
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CORE_DIR}/src/*.cpp)
set(FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -g -O1)

add_library(core_fuzz STATIC ${CORE_SOURCES})
target_include_directories(core_fuzz PUBLIC ${CORE_DIR}/include)
target_link_libraries(core_fuzz PUBLIC Eigen3::Eigen yaml-cpp)
target_compile_options(core_fuzz PRIVATE ${FUZZ_FLAGS} -fsanitize=fuzzer-no-link -Wall -Wextra
                       -Wpedantic)

add_executable(fuzz_config config_fuzzer.cpp)
target_link_libraries(fuzz_config PRIVATE core_fuzz)
target_compile_options(fuzz_config PRIVATE ${FUZZ_FLAGS} -fsanitize=fuzzer -Wall -Wextra -Wpedantic)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
target_compile_definitions(fuzz_config PRIVATE
  CONTINUUM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/..")
