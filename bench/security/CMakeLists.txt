# bench_security: the five-agent lockstep flight secured vs unsecured (real-time
# factor, tick round trip, discovery time), alternating runs (Python;
# continuum-launch, continuum-pki). Not a test: `make bench` or build/bin/bench_security.
configure_file(security ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/bench_security COPYONLY)
