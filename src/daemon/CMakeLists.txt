# leakd. leakd_daemon holds everything but main(), so that the tests build the daemon around a
# test double of the DAQ.
add_library(leakd_daemon
  src/client_connection.cpp
  src/client_hub.cpp
  src/command_desk.cpp
  src/config_fingerprint.cpp
  src/config_report.cpp
  src/cycle_clock.cpp
  src/daemon.cpp
  src/event_loop.cpp
  src/event_publisher.cpp
  src/journal_sink.cpp
  src/latency_histogram.cpp
  src/leakd_main.cpp
  src/logging.cpp
  src/names.cpp
  src/peer_credentials.cpp
  src/recorder.cpp
  src/recording_sink.cpp
  src/rt_loop.cpp
  src/rt_thread.cpp
  src/socket_sink.cpp
  src/status_report.cpp
  src/supervisor.cpp
  src/systemd_notifier.cpp
  src/systemd_sink.cpp
  src/unix_listener.cpp
  src/valve_control.cpp)
target_include_directories(leakd_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(leakd_daemon PUBLIC LEAKD_VERSION="${PROJECT_VERSION}")
target_link_libraries(leakd_daemon
  PUBLIC leakd_hal leakd_common leakd_core Threads::Threads
  PRIVATE spdlog::spdlog CLI11::CLI11 PkgConfig::SYSTEMD yaml-cpp leakd_warnings)

# The drivers leakd can run on: the board, the simulated plant, a recording.
add_library(leakd_daq_factory src/daq_factory.cpp)
target_link_libraries(leakd_daq_factory PUBLIC leakd_daemon leakd_hal_sim PRIVATE leakd_warnings)

add_executable(leakd src/main.cpp)
target_link_libraries(leakd PRIVATE leakd_daq_factory leakd_warnings)
install(TARGETS leakd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
