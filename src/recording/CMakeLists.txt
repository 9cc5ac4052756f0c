# leakd_recording: the per-cycle CSV recording (docs/recording.md), its row format (leakd and
# leaksim write it) and its strict reader (ReplayDaq, leaksim impose, the tests).
add_library(leakd_recording src/recording_format.cpp src/recording_reader.cpp)
target_include_directories(leakd_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The reader reports a bad cell as a ConfigError (file, line, column) like the configuration.
target_link_libraries(leakd_recording PUBLIC leakd_core_types leakd_config_error PRIVATE leakd_warnings)
