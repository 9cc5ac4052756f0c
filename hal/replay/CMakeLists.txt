# leakd_hal_replay: the replay driver, ReplayDaq, a recording (docs/recording.md) played back as
# the board.
add_library(leakd_hal_replay replay_daq.cpp replay_driver.cpp replay_settings.cpp)
add_library(leakd::hal_replay ALIAS leakd_hal_replay)
target_include_directories(leakd_hal_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_hal_replay PUBLIC leakd_hal leakd_recording PRIVATE leakd_warnings)
