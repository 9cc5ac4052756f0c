# Hardware-in-the-loop tests: the detector on SimDaq (the simulated plant behind the DAQ, the
# whole conversion chain) on a simulated clock. The accuracy floors of issue 3 and the targets of
# issue 4 (docs/accuracy.md). Tests labelled `long` run in the release build only (scripts/test).
leakd_add_test(test_hil_accuracy SOURCES test_accuracy.cpp hil_support.cpp LIBS leakd_sim LABELS hil)
leakd_add_test(test_hil_targets SOURCES test_targets.cpp hil_support.cpp LIBS leakd_sim LABELS long)

# leakd and leakctl themselves, as an operator uses them, on SimDaq with the simulated clock
# (issue 6 §7). The binaries are run, not linked: the tests see what a user sees.
leakd_add_test(test_hil_leakd SOURCES test_leakd_workflow.cpp LIBS nlohmann_json::nlohmann_json
               LABELS hil)
target_compile_definitions(test_hil_leakd PRIVATE LEAKD_BIN="$<TARGET_FILE:leakd>"
                           LEAKCTL_BIN="$<TARGET_FILE:leakctl>" LEAKSIM_BIN="$<TARGET_FILE:leaksim>")
add_dependencies(test_hil_leakd leakd leakctl leaksim)
