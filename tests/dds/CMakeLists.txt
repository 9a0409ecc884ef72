continuum_test(test_convert SOURCES test_convert.cpp LIBS continuum_dds_roles LABELS unit)
