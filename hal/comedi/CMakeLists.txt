# leakd_hal_comedi: the comedi driver, ComediDaq, the real board through comedilib (libcomedi.so.0
# from Debian's libcomedi0; scripts/comedi-vm-test copies it into its initramfs with the other
# shared libraries); a program that registers only the driver's settings pulls none of it in.
add_library(leakd_hal_comedi comedi_daq.cpp comedi_driver.cpp comedi_settings.cpp)
add_library(leakd::hal_comedi ALIAS leakd_hal_comedi)
target_include_directories(leakd_hal_comedi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_hal_comedi PUBLIC leakd_hal PkgConfig::COMEDI PRIVATE leakd_warnings)
