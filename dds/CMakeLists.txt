# continuum_dds: RAII over Fast DDS, QoS presets and topic names. Nodes only.
add_library(continuum_dds src/dds.cpp src/alive.cpp src/convert.cpp src/profile.cpp
  src/grants.cpp src/security.cpp)
target_include_directories(continuum_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(continuum_dds PUBLIC continuum_msgs continuum_px4_msgs continuum_core fastrtps fastcdr
  PRIVATE OpenSSL::Crypto tinyxml2::tinyxml2)
target_compile_options(continuum_dds PRIVATE ${CONTINUUM_WARNINGS})
