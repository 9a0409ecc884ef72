# continuum-launch: the team launcher. Process management lives in a DDS-free
# library so that tests can drive it with plain shell children.
add_library(continuum_launchlib process.cpp launcher.cpp startup.cpp)
target_include_directories(continuum_launchlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Header-only use of the identity names (continuum/dds/grants.hpp); no Fast DDS.
target_include_directories(continuum_launchlib PRIVATE ${PROJECT_SOURCE_DIR}/dds/include)
target_link_libraries(continuum_launchlib PUBLIC continuum_core nlohmann_json::nlohmann_json
                      PRIVATE CLI11::CLI11)
target_compile_options(continuum_launchlib PRIVATE ${CONTINUUM_WARNINGS})
target_compile_definitions(continuum_launchlib PRIVATE
  CONTINUUM_DEFAULT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

add_executable(continuum-launch main.cpp)
target_link_libraries(continuum-launch PRIVATE continuum_launchlib continuum_dds continuum_pkilib)
target_compile_options(continuum-launch PRIVATE ${CONTINUUM_WARNINGS})
