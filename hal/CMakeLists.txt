# hal/: the Daq interface, the 4–20 mA conversions and the drivers.
# leakd_hal: interface, conversions, ReplayDaq and ComediDaq. libcomedi is linked statically
# (Debian ships only libcomedi.a), which also lets the comedi-vm test run in a bare initramfs.
add_library(leakd_hal
  src/input_conversion.cpp
  src/valve_outputs.cpp
  replay/replay_daq.cpp
  comedi/comedi_daq.cpp)
add_library(leakd::hal ALIAS leakd_hal)
target_include_directories(leakd_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_hal PUBLIC leakd_common leakd_core PkgConfig::COMEDI
                      PRIVATE leakd_warnings)

# leakd_hal_sim: SimDaq, the board with the simulated plant behind it (tests, leaksim, HIL).
add_library(leakd_hal_sim sim/sim_daq.cpp)
add_library(leakd::hal_sim ALIAS leakd_hal_sim)
target_link_libraries(leakd_hal_sim PUBLIC leakd_hal leakd_plant PRIVATE leakd_warnings)
