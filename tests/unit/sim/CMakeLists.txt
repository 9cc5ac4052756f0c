leakd_add_test(test_sim SOURCES test_sweep.cpp LIBS leakd_sim)
