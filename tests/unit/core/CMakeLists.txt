leakd_add_test(test_core
  SOURCES
    test_pipe_parameters.cpp
    test_moc_observer.cpp
    test_state_space.cpp
    test_friction.cpp
    test_leak_locator.cpp
    test_detector.cpp
    test_engine.cpp
    test_building_blocks.cpp
    test_learning.cpp
    test_steadiness.cpp
    test_drifting_level_filter.cpp
    test_resolution_estimator.cpp
  LIBS leakd_core GTEST_MAIN)

# Its own binary: it replaces the global operator new to count allocations.
leakd_add_test(test_core_allocation SOURCES test_allocation.cpp LIBS leakd_core GTEST_MAIN)
# g++ 12 cannot see that the replaced operator new pairs with the replaced operator delete.
target_compile_options(test_core_allocation PRIVATE -Wno-mismatched-new-delete)
# The counting operator new (tests/support/counting_new.hpp).
target_include_directories(test_core_allocation PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
