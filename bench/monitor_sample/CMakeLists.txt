# The monitor's cost per sample: evaluate the four constraints for the whole
# team at one tick and fold the result into the judge.
if(benchmark_FOUND)
  add_executable(bench_monitor_sample main.cpp)
  target_link_libraries(bench_monitor_sample PRIVATE continuum_monitorlib benchmark::benchmark)
  target_compile_definitions(bench_monitor_sample PRIVATE CONTINUUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(bench_monitor_sample PRIVATE ${CONTINUUM_WARNINGS})
  add_dependencies(benchmarks bench_monitor_sample)
endif()
