leakd_add_test(test_ctl SOURCES test_fleet.cpp test_formatting.cpp test_instance.cpp
               LIBS leakd_ctl leakd_ctl_fleet GTEST_MAIN)
