# continuum-pki: a team's DDS Security PKI. The library is shared with
# continuum-launch (a PKI per run) and the tests.
add_library(continuum_pkilib pki.cpp)
target_include_directories(continuum_pkilib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(continuum_pkilib PUBLIC continuum_dds PRIVATE OpenSSL::Crypto
  nlohmann_json::nlohmann_json)
target_compile_options(continuum_pkilib PRIVATE ${CONTINUUM_WARNINGS})

add_executable(continuum-pki main.cpp)
target_link_libraries(continuum-pki PRIVATE continuum_pkilib CLI11::CLI11)
target_compile_options(continuum-pki PRIVATE ${CONTINUUM_WARNINGS})
