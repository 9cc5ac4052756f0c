leakd_add_test(test_sim SOURCES test_sweep.cpp test_impose.cpp LIBS leakd_sim)

# leaksim impose from the command line: a 2 % leak on a real bench run (tests/data/whut-bench),
# and a leak the cropped recording ends before (exit 2, the scenario's key in the message).
set(impose_args --config ${PROJECT_SOURCE_DIR}/config/prototype-sim.yaml
    --scenario ${PROJECT_SOURCE_DIR}/tests/data/whut-bench/leak-at-450s.yaml
    --recording ${PROJECT_SOURCE_DIR}/tests/data/whut-bench/run2-2pumps.csv)
add_test(NAME LeaksimImpose.Run2 COMMAND leaksim impose ${impose_args})
set_tests_properties(LeaksimImpose.Run2 PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "\"truth\":{\"leak_flow_m3s\":[0-9.e-]+,\"leak_start_s\":450.0,\"position_m\":42.5}")
add_test(NAME LeaksimImpose.LeakAfterTheCrop COMMAND leaksim impose ${impose_args} --to 400)
set_tests_properties(LeaksimImpose.LeakAfterTheCrop PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME LeaksimImpose.LeakAfterTheCropMessage
         COMMAND leaksim impose ${impose_args} --to 400)
set_tests_properties(LeaksimImpose.LeakAfterTheCropMessage PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "leak-at-450s.yaml:[0-9]+:[0-9]+: leaks\\[0\\]\\.t_s: the leak starts at 450 s")

# leaksim replay on another driver than the recording's (the registry, hal/driver_registry.hpp):
# the simulated plant for 50 cycles.
add_test(NAME LeaksimReplay.OnTheSimDriver
         COMMAND leaksim replay --config ${PROJECT_SOURCE_DIR}/config/prototype-sim.yaml
                 --driver sim --cycles 50)
set_tests_properties(LeaksimReplay.OnTheSimDriver PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "\"samples\":50,")
