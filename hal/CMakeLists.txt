# hal/: the Daq interface, the 4–20 mA conversions, and one folder per driver (comedi, sim,
# replay), each its own library, so that a program links only the drivers it registers.
# leakd_hal: the interface and the conversions; no driver.
add_library(leakd_hal src/input_conversion.cpp src/valve_outputs.cpp)
add_library(leakd::hal ALIAS leakd_hal)
target_include_directories(leakd_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_hal PUBLIC leakd_config leakd_core PRIVATE leakd_warnings)

add_subdirectory(comedi)
add_subdirectory(sim)
add_subdirectory(replay)
