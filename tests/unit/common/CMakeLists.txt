leakd_add_test(test_common SOURCES test_config_loader.cpp test_mqtt_config.cpp test_yaml_reader.cpp
               LIBS leakd_config)
leakd_add_test(test_common_plant SOURCES test_plant_config.cpp test_scenario_loader.cpp
               LIBS leakd_scenario)
# Every kept fuzzing failure and every seed through the fuzz targets' entry points (tests/fuzz).
include(${PROJECT_SOURCE_DIR}/tests/fuzz/entry_points.cmake)
leakd_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp LIBS leakd_fuzz_entry)
