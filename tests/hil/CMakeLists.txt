# Hardware-in-the-loop tests: the detector on SimDaq (the simulated plant behind the DAQ, the
# whole conversion chain) on a simulated clock. The accuracy floors of issue 3 and the targets of
# issue 4 (docs/accuracy.md). Tests labelled `long` run in the release build only (scripts/test).
# A test (or program) that runs leakd, leakctl and leaksim as processes: their paths, and they
# are built first.
function(leakd_runs_programs target)
  target_compile_definitions(${target} PRIVATE LEAKD_BIN="$<TARGET_FILE:leakd>"
                             LEAKCTL_BIN="$<TARGET_FILE:leakctl>" LEAKSIM_BIN="$<TARGET_FILE:leaksim>")
  add_dependencies(${target} leakd leakctl leaksim)
endfunction()

leakd_add_test(test_hil_accuracy SOURCES test_accuracy.cpp hil_support.cpp LIBS leakd_sim LABELS hil)
leakd_add_test(test_hil_targets SOURCES test_targets.cpp hil_support.cpp LIBS leakd_sim LABELS long)
leakd_add_test(test_hil_real_bench SOURCES test_real_bench.cpp LIBS leakd_sim LABELS hil)
leakd_add_test(test_hil_tsnet_replay SOURCES test_tsnet_replay.cpp LIBS leakd_sim leakd_hal_replay LABELS hil)
leakd_add_test(test_hil_long_line SOURCES test_long_line.cpp hil_support.cpp LIBS leakd_sim LABELS hil)
leakd_add_test(test_hil_recorded_temperatures SOURCES test_recorded_temperatures.cpp hil_support.cpp
               LIBS leakd_sim LABELS hil)

# leakd and leakctl themselves, as an operator uses them, on SimDaq with the simulated clock
# (issue 6 §7). The binaries are run, not linked: the tests see what a user sees.
leakd_add_test(test_hil_leakd SOURCES test_leakd_workflow.cpp leakd_process.cpp
               LIBS nlohmann_json::nlohmann_json LABELS hil GTEST_MAIN)

# Fault injection end to end (issue 8 §2, docs/reliability.md §2): signal faults, DAQ errors,
# clock jumps and overruns, recording faults, SIGKILL and restart, configuration errors.
# The real-clock cases (FaultsClock) run alone: they count deadline misses.
leakd_add_test(test_hil_faults SOURCES test_faults.cpp leakd_process.cpp
               LIBS leakd_recording nlohmann_json::nlohmann_json LABELS hil
               SERIAL_TESTS "FaultsClock.*")

# leaksim and leakd run one cycle (daemon::Cycle): the same scenario and seed give the same
# recording, row for row (issue 14 §3).
leakd_add_test(test_hil_one_cycle SOURCES test_one_cycle.cpp leakd_process.cpp
               LIBS nlohmann_json::nlohmann_json LABELS hil)

foreach(t test_hil_leakd test_hil_faults test_hil_one_cycle)
  leakd_runs_programs(${t})
endforeach()

# Socket abuse (issue 8 §3): the real leakd on SimDaq on the real clock, abused through its
# socket; docs/reliability.md §3 quotes what the last test prints.
# Alone (SERIAL): it asserts that no deadline is missed on the real clock.
leakd_add_test(test_hil_socket_abuse SOURCES test_socket_abuse.cpp
               LIBS nlohmann_json::nlohmann_json Threads::Threads LABELS hil SERIAL
               GTEST_MAIN)
leakd_runs_programs(test_hil_socket_abuse)

# The MQTT publisher with a real broker (issue 16 §5, docs/fleet.md "Tests"): mosquitto started by
# the test on a loopback port; leakd on the real clock at x50.
leakd_add_test(test_hil_mqtt SOURCES test_mqtt.cpp mqtt_broker.cpp leakd_process.cpp
               LIBS nlohmann_json::nlohmann_json PkgConfig::MOSQUITTO Threads::Threads LABELS hil
               GTEST_MAIN)
leakd_runs_programs(test_hil_mqtt)

# TLS (a throw-away CA, server and client certificates) and a password against a real mosquitto
# (issue 16 §2, docs/fleet.md "Security"). The refused cases assert that no deadline is missed on
# the real clock: alone.
leakd_add_test(test_hil_mqtt_tls SOURCES test_mqtt_tls.cpp mqtt_broker.cpp leakd_process.cpp
               LIBS nlohmann_json::nlohmann_json PkgConfig::MOSQUITTO Threads::Threads LABELS hil
               SERIAL_TESTS "MqttTlsRefused.*" GTEST_MAIN)
leakd_runs_programs(test_hil_mqtt_tls)

# leakctl --instance (issue 16 §1).
leakd_add_test(test_hil_instances SOURCES test_instances.cpp leakd_process.cpp
               LIBS nlohmann_json::nlohmann_json LABELS hil GTEST_MAIN)
leakd_runs_programs(test_hil_instances)

# The fleet's scale on this machine (issue 16 §6): a program, not a test; scripts/fleet-scale.
add_executable(fleet_scale fleet_scale.cpp mqtt_broker.cpp leakd_process.cpp)
target_link_libraries(fleet_scale PRIVATE nlohmann_json::nlohmann_json PkgConfig::MOSQUITTO
                      Threads::Threads leakd_warnings)
target_compile_definitions(fleet_scale PRIVATE LEAKD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
leakd_runs_programs(fleet_scale)
# SCADA through Modbus TCP (issue 15 §5, docs/scada.md): leakd on SimDaq with the simulated
# clock, read and commanded by mbpoll and python3-pymodbus (tests/hil/modbus_client.py).
leakd_add_test(test_hil_modbus_clients SOURCES test_modbus_clients.cpp leakd_process.cpp
               LIBS nlohmann_json::nlohmann_json LABELS hil GTEST_MAIN)
leakd_runs_programs(test_hil_modbus_clients)

# The Modbus server abused on the real clock (issue 15 §4): alone, it counts deadline misses.
leakd_add_test(test_hil_modbus_abuse SOURCES test_modbus_abuse.cpp leakd_process.cpp
               LIBS nlohmann_json::nlohmann_json PkgConfig::MODBUS Threads::Threads LABELS hil
               SERIAL GTEST_MAIN)
leakd_runs_programs(test_hil_modbus_abuse)
