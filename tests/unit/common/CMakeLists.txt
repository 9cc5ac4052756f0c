leakd_add_test(test_common SOURCES test_config_loader.cpp test_yaml_reader.cpp LIBS leakd_common)
leakd_add_test(test_common_plant SOURCES test_plant_config.cpp test_scenario_loader.cpp
               LIBS leakd_common)
