continuum_test(test_convert SOURCES test_convert.cpp LIBS continuum_node LABELS unit)
continuum_test(test_dds_lease SOURCES test_lease.cpp LIBS continuum_dds LABELS unit)
continuum_test(test_dds_ports SOURCES test_ports.cpp LIBS continuum_dds LABELS unit)
continuum_test(test_px4_layouts SOURCES test_px4_layouts.cpp LIBS continuum_node LABELS unit)
