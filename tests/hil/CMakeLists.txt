# Hardware-in-the-loop tests: the detector on SimDaq (the simulated plant behind the DAQ, the
# whole conversion chain) on a simulated clock. The accuracy floors of issue 3 and the targets of
# issue 4 (docs/accuracy.md). Tests labelled `long` run in the release build only.
leakd_add_test(test_hil_accuracy SOURCES test_accuracy.cpp hil_support.cpp LIBS leakd_sim LABELS hil)
leakd_add_test(test_hil_targets SOURCES test_targets.cpp hil_support.cpp LIBS leakd_sim LABELS "hil;long")
