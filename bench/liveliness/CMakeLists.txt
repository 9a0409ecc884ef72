add_executable(bench_liveliness main.cpp)
target_link_libraries(bench_liveliness PRIVATE continuum_dds CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(bench_liveliness PRIVATE ${CONTINUUM_WARNINGS})
add_dependencies(benchmarks bench_liveliness)
