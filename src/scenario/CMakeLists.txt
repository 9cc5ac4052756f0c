# leakd_scenario: scenario files (docs/configuration.md, "Scenarios") read into the simulated
# plant's Scenario, for SimDaq, leaksim and the tests.
add_library(leakd_scenario src/scenario_loader.cpp)
target_include_directories(leakd_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_scenario PUBLIC leakd_config leakd_plant PRIVATE leakd_warnings)
