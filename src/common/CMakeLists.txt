# leakd_common: configuration types and loader (yaml-cpp), protocol encoding, logging setup.
add_library(leakd_common
  src/config_error.cpp
  src/config_loader.cpp
  src/daemon_config.cpp
  src/daq_config.cpp
  src/detector_config.cpp
  src/pipe_config.cpp
  src/plant_config.cpp
  src/protocol.cpp
  src/recording_format.cpp
  src/recording_reader.cpp
  src/scenario_loader.cpp
  src/yaml_reader.cpp)
add_library(leakd::common ALIAS leakd_common)
target_include_directories(leakd_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_common PUBLIC leakd_core leakd_plant yaml-cpp PRIVATE leakd_warnings)
target_link_libraries(leakd_common PUBLIC nlohmann_json::nlohmann_json)
