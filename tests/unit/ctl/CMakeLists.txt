leakd_add_test(test_ctl SOURCES test_formatting.cpp test_instance.cpp LIBS leakd_ctl GTEST_MAIN)
