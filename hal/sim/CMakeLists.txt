# leakd_hal_sim: SimDaq, the board with the simulated plant behind it (tests, leaksim, HIL).
add_library(leakd_hal_sim sim_daq.cpp)
add_library(leakd::hal_sim ALIAS leakd_hal_sim)
target_include_directories(leakd_hal_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_hal_sim PUBLIC leakd_hal leakd_plant PRIVATE leakd_warnings)
