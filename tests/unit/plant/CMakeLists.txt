set(plant_test_definitions LEAKD_TSNET_DIR="${PROJECT_SOURCE_DIR}/tests/data/tsnet")

leakd_add_test(test_plant
  SOURCES
    test_friction.cpp
    test_hydraulics.cpp
    test_instrument_models.cpp
    test_instruments.cpp
    test_prototype.cpp
    test_temperature.cpp
    test_tsnet.cpp
  LIBS leakd_plant GTEST_MAIN)
# The instrument and friction tests reach into the plant's private headers.
target_include_directories(test_plant PRIVATE ${PROJECT_SOURCE_DIR}/src/plant/src)
target_compile_definitions(test_plant PRIVATE ${plant_test_definitions})

# Its own binary: it replaces the global operator new to count allocations.
leakd_add_test(test_plant_allocation SOURCES test_plant_allocation.cpp LIBS leakd_plant GTEST_MAIN)
target_compile_definitions(test_plant_allocation PRIVATE ${plant_test_definitions})
# g++ 12 cannot see that the replaced operator new pairs with the replaced operator delete.
target_compile_options(test_plant_allocation PRIVATE -Wno-mismatched-new-delete)
# The counting operator new (tests/support/counting_new.hpp).
target_include_directories(test_plant_allocation PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
