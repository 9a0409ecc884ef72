# bench_discovery: time from launch until every agent matched its in-neighbours,
# multicast vs discovery server, 5/20/50 agents (Python; continuum-agent). Not a
# test: `make bench` or build/bin/bench_discovery.
configure_file(discovery ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/bench_discovery COPYONLY)
