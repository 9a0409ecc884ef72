# bench_team_amplification: the local-communication amplification bound of
# generated teams against N (Python; continuum-team). `make bench` or
# build/bin/bench_team_amplification --plot FILE; figures in docs/theory.md.
configure_file(amplification ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/bench_team_amplification COPYONLY)
