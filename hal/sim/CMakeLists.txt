# leakd_hal_sim: the sim driver, SimDaq, the board with the simulated plant behind it (tests,
# leaksim, HIL, leakd --scenario).
add_library(leakd_hal_sim sim_daq.cpp sim_driver.cpp sim_settings.cpp)
add_library(leakd::hal_sim ALIAS leakd_hal_sim)
target_include_directories(leakd_hal_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_hal_sim PUBLIC leakd_hal leakd_plant PRIVATE leakd_scenario
                      leakd_warnings)
