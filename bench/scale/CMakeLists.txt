# bench_scale: generated teams (5..100 agents) flown in lockstep with the monitor, per
# vehicle interface and discovery mode: real-time factor, exchange round trip, discovery
# time, CPU and peak RSS per process kind (Python; continuum-launch). Not a test:
# build/bin/bench_scale (docs/performance.md).
configure_file(scale ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/bench_scale @ONLY)
# bench_scale_netns: a generated team of local followers (default 200) on four network
# namespace "hosts", no discovery flag (root; Python; continuum-launch --netns-hosts).
configure_file(scale_netns ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/bench_scale_netns @ONLY)
