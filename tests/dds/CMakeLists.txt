continuum_test(test_convert SOURCES test_convert.cpp LIBS continuum_node LABELS unit)
continuum_test(test_dds_lease SOURCES test_lease.cpp LIBS continuum_dds LABELS unit)
continuum_test(test_dds_ports SOURCES test_ports.cpp LIBS continuum_dds LABELS unit)
continuum_test(test_node_bounded SOURCES test_bounded.cpp LIBS continuum_node LABELS unit)
