# leakd's unit tests: protocol, configuration, the real-time loop (behaviour, no allocation,
# no system call) and the supervisor on a test double of the DAQ.
leakd_add_test(test_daemon
  SOURCES
    test_protocol.cpp
    test_daemon_config.cpp
    test_latency_histogram.cpp
    test_valve_control.cpp
    test_rt_loop.cpp
    test_recorder.cpp
    test_event_loop.cpp
    test_journal_sink.cpp
  LIBS leakd_daemon leakd_ctl yaml-cpp spdlog::spdlog)

# The cycle alone links neither the daemon nor its sockets (leaksim runs it too).
leakd_add_test(test_cycle SOURCES test_cycle.cpp LIBS leakd_cycle leakd_hal_sim leakd_scenario)

# Its own binary: it replaces the global operator new (and malloc) to count allocations.
leakd_add_test(test_rt_allocation SOURCES test_rt_allocation.cpp LIBS leakd_daemon)
# g++ 12 cannot see that the replaced operator new pairs with the replaced operator delete.
target_compile_options(test_rt_allocation PRIVATE -Wno-mismatched-new-delete)
# The counting operator new (tests/support/counting_new.hpp).
target_include_directories(test_rt_allocation PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# Its own binary: it forks and installs a seccomp filter in the child.
leakd_add_test(test_rt_syscalls SOURCES test_rt_syscalls.cpp LIBS leakd_daemon leakd_hal_sim
               leakd_scenario)

# leakd in-process on the test double: the socket, its abuse, credentials, reload, systemd.
# Serial: the abuse test asserts that no deadline is missed on the real clock.
leakd_add_test(test_supervisor SOURCES test_supervisor.cpp test_sd_notify.cpp
               LIBS leakd_daemon yaml-cpp SERIAL)

# The MQTT publisher's spool (docs/fleet.md "Nothing lost").
leakd_add_test(test_mqtt_spool SOURCES test_mqtt_spool.cpp LIBS leakd_daemon)
# Two instances never share a DAQ channel (docs/fleet.md "Instances").
leakd_add_test(test_daq_channel_lock SOURCES test_daq_channel_lock.cpp LIBS leakd_daemon)
# The Modbus TCP server (docs/scada.md): its configuration, register map, allow-list, and the
# server in-process against libmodbus' client and raw sockets.
leakd_add_test(test_modbus
  SOURCES
    test_modbus_config.cpp
    test_modbus_allow_list.cpp
    test_modbus_register_map.cpp
    test_modbus_server.cpp
  LIBS leakd_daemon yaml-cpp PkgConfig::MODBUS)
