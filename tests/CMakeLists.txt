add_subdirectory(unit)
add_subdirectory(link)
add_subdirectory(hil)
add_subdirectory(comedi-vm)
if(LEAKD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# The units as systemd reads them (issue 16 §1): `systemd-analyze verify` clean (the template as
# an instance too), exposure at most 2.5 (scripts/check-unit).
find_program(LEAKD_SYSTEMD_ANALYZE systemd-analyze)
if(LEAKD_SYSTEMD_ANALYZE)
  foreach(unit leakd.service leakd@.service)
    add_test(NAME CheckUnit.${unit}
             COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-unit --max-exposure 2.5
                     ${PROJECT_SOURCE_DIR}/packaging/systemd/${unit})
    set_tests_properties(CheckUnit.${unit} PROPERTIES LABELS unit)
  endforeach()
endif()
