# hal/: the Daq interface, the 4–20 mA conversions, the driver registry, and one folder per
# driver, each its own library, so that a program links only the drivers it registers.
# leakd_hal: the interface, the conversions and the registry (driver_registry.hpp); no driver.
add_library(leakd_hal src/driver_registry.cpp src/input_conversion.cpp src/valve_outputs.cpp)
add_library(leakd::hal ALIAS leakd_hal)
target_include_directories(leakd_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_hal PUBLIC leakd_config leakd_core PRIVATE leakd_warnings)

# The drivers, one line each, in the order their names are listed in messages. A driver NAME
# is the folder hal/NAME/ with the target leakd_hal_NAME (driver_registration.cmake says what
# it provides); leakd, leaksim and the tests register every driver listed here.
set(LEAKD_DRIVERS)
list(APPEND LEAKD_DRIVERS comedi)  # ComediDaq: the real board through libcomedi
list(APPEND LEAKD_DRIVERS sim)     # SimDaq: the simulated plant behind the board
list(APPEND LEAKD_DRIVERS replay)  # ReplayDaq: a recording played back

foreach(driver IN LISTS LEAKD_DRIVERS)
  add_subdirectory(${driver})
endforeach()
set(LEAKD_DRIVERS ${LEAKD_DRIVERS} PARENT_SCOPE)
include(${CMAKE_CURRENT_SOURCE_DIR}/driver_registration.cmake)
