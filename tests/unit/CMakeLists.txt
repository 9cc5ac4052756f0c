# leakd_add_test(NAME SOURCES... LIBS ... [LABELS ...] [GTEST_MAIN]): one GoogleTest binary, its
# cases registered with CTest one by one. Its main (tests/support/test_main.cpp) registers every
# driver's keys of `daq:`, so that it reads any configuration; GTEST_MAIN: GoogleTest's own main,
# for the binaries that read none (core, plant, leakctl, the process-level HIL tests).
function(leakd_add_test name)
  cmake_parse_arguments(T "SERIAL;GTEST_MAIN" "SERIAL_TESTS" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gmock leakd_warnings)
  if(T_GTEST_MAIN)
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
  else()
    target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/test_main.cpp)
    target_link_libraries(${name} PRIVATE GTest::gtest)
    leakd_register_drivers(${name} SETTINGS_ONLY DRIVERS ${LEAKD_DRIVERS})
  endif()
  target_compile_definitions(${name} PRIVATE LEAKD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Helpers shared by several binaries (tests/support).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  # One label per binary: gtest_discover_tests does not pass a list through to
  # set_tests_properties intact.
  list(LENGTH T_LABELS n)
  if(n GREATER 1)
    message(FATAL_ERROR "leakd_add_test(${name}): one label only, got ${T_LABELS}")
  endif()
  # SERIAL: timing is asserted (deadlines on the real clock), so no other test beside it.
  if(T_SERIAL)
    set(serial RUN_SERIAL TRUE)
  else()
    set(serial)
  endif()
  if(T_SERIAL_TESTS)
    # SERIAL_TESTS: a gtest filter of the tests that run alone; the others run beside others.
    gtest_discover_tests(${name} TEST_FILTER "-${T_SERIAL_TESTS}"
                         PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
    gtest_discover_tests(${name} TEST_FILTER "${T_SERIAL_TESTS}"
                         PROPERTIES LABELS "${T_LABELS}" RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" ${serial} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(common)
add_subdirectory(plant)
add_subdirectory(hal)
add_subdirectory(daemon)
add_subdirectory(sim)
add_subdirectory(ctl)
