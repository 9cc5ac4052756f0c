# leaksim: the offline tool. leakd_sim holds everything but main() so that tests use it.
add_library(leakd_sim
  src/event_log.cpp
  src/impose.cpp
  src/offline_loop.cpp
  src/recording_file.cpp
  src/run_summary.cpp
  src/scenario_run.cpp
  src/sweep.cpp
  src/threshold_tuning.cpp)
target_include_directories(leakd_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_sim PUBLIC leakd_cycle leakd_hal_sim leakd_hal_replay leakd_hal leakd_config leakd_scenario leakd_recording
                      leakd_protocol leakd_core
                      Threads::Threads PRIVATE leakd_warnings)

add_executable(leaksim src/leaksim_main.cpp)
target_link_libraries(leaksim PRIVATE leakd_sim CLI11::CLI11 leakd_warnings)
# `leaksim replay --driver` runs on any of them (hal/CMakeLists.txt).
leakd_register_drivers(leaksim DRIVERS ${LEAKD_DRIVERS})
install(TARGETS leaksim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
