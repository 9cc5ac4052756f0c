# The comedi-vm test's two programs (scripts/comedi-vm-test runs them in a VM against the
# kernel's comedi_test driver): leakd's side and the plant's side of the loopback.
add_executable(comedi_vm_leakd leakd_side.cpp loopback_wires.cpp)
target_link_libraries(comedi_vm_leakd PRIVATE leakd_hal_comedi leakd_scenario leakd_plant
                      leakd_core leakd_warnings)
# g++ 12 cannot see that the replaced operator new pairs with the replaced operator delete.
target_compile_options(comedi_vm_leakd PRIVATE -Wno-mismatched-new-delete)
# The counting operator new (tests/support/counting_new.hpp).
target_include_directories(comedi_vm_leakd PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
# Every driver's keys of `daq:` (the loopback configuration is a board's file); ComediDaq is
# built directly.
leakd_register_drivers(comedi_vm_leakd SETTINGS_ONLY DRIVERS ${LEAKD_DRIVERS})

add_executable(comedi_vm_plant plant_side.cpp loopback_wires.cpp)
target_link_libraries(comedi_vm_plant PRIVATE leakd_hal_comedi leakd_scenario leakd_plant
                      leakd_core leakd_warnings)
leakd_register_drivers(comedi_vm_plant SETTINGS_ONLY DRIVERS ${LEAKD_DRIVERS})
