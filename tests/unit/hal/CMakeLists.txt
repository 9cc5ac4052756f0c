leakd_add_test(test_hal
  SOURCES
    test_conversions.cpp
    test_daq_config.cpp
    test_recording_reader.cpp
    test_replay_daq.cpp
    test_recording_resampling.cpp
    test_sim_daq.cpp
    test_temperature_inputs.cpp
  LIBS leakd_hal_sim leakd_hal_replay leakd_scenario)

# Its own binary: it replaces the global operator new to count allocations.
leakd_add_test(test_hal_allocation SOURCES test_hal_allocation.cpp LIBS leakd_hal_sim leakd_hal_replay
               leakd_scenario)
# g++ 12 cannot see that the replaced operator new pairs with the replaced operator delete.
target_compile_options(test_hal_allocation PRIVATE -Wno-mismatched-new-delete)
# The counting operator new (tests/support/counting_new.hpp).
target_include_directories(test_hal_allocation PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
