# leakd_cycle: one period's work without a clock or a socket (read, convert, step, commands with
# the valve safety rules, write, the snapshot; the failure policy). The real-time loop drives it,
# and leaksim (src/sim) drives the same cycle, linking this and not the daemon.
add_library(leakd_cycle
  src/cycle.cpp
  src/names.cpp
  src/valve_control.cpp)
target_include_directories(leakd_cycle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_cycle PUBLIC leakd_hal leakd_config leakd_core PRIVATE leakd_warnings)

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
  src/daq_channel_lock.cpp
  src/event_loop.cpp
  src/event_publisher.cpp
  src/journal_sink.cpp
  src/latency_histogram.cpp
  src/leakd_main.cpp
  src/logging.cpp
  src/modbus_allow_list.cpp
  src/modbus_register_map.cpp
  src/modbus_server.cpp
  src/modbus_sink.cpp
  src/mqtt_publisher.cpp
  src/mqtt_sink.cpp
  src/mqtt_spool.cpp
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
  src/unix_listener.cpp)
target_include_directories(leakd_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(leakd_daemon PUBLIC LEAKD_VERSION="${PROJECT_VERSION}")
target_link_libraries(leakd_daemon
  PUBLIC leakd_cycle leakd_hal leakd_config leakd_protocol leakd_recording leakd_core Threads::Threads
  PRIVATE spdlog::spdlog CLI11::CLI11 PkgConfig::SYSTEMD PkgConfig::MOSQUITTO PkgConfig::MODBUS
          yaml-cpp leakd_warnings)

add_executable(leakd src/main.cpp)
target_link_libraries(leakd PRIVATE leakd_daemon leakd_warnings)
# The drivers leakd can run on (hal/CMakeLists.txt): the board, the simulated plant, a recording.
leakd_register_drivers(leakd DRIVERS ${LEAKD_DRIVERS})
install(TARGETS leakd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
