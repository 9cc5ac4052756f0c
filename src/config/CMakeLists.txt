# leakd_config: the configuration file (docs/configuration.md) as plain structs, and its strict
# YAML loader. The core validates the pipe and detector sections, so it is linked; the `plant:`
# section needs only the plant's value types: its model checks it through the sim driver
# (daq_drivers.hpp), so that a program without that driver links no simulated plant.
# leakd_config_error: the error of any input file (configuration, scenario, recording) that
# names file, line, column and key; alone, so that the recording's reader needs no YAML.
add_library(leakd_config_error src/config_error.cpp)
target_include_directories(leakd_config_error PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_config_error PRIVATE leakd_warnings)

add_library(leakd_config
  src/config_loader.cpp
  src/daemon_config.cpp
  src/daq_config.cpp
  src/daq_drivers.cpp
  src/detector_config.cpp
  src/mqtt_config.cpp
  src/modbus_config.cpp
  src/pipe_config.cpp
  src/plant_config.cpp
  src/yaml_reader.cpp)
target_include_directories(leakd_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_config PUBLIC leakd_config_error leakd_core leakd_plant_types yaml-cpp PRIVATE leakd_warnings)
