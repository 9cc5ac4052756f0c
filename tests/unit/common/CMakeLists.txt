leakd_add_test(test_common SOURCES test_config_loader.cpp test_yaml_reader.cpp LIBS leakd_common)
