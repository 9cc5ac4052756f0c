# leakd_add_test(NAME SOURCES... LIBS ... [LABELS ...]): one GoogleTest binary, its cases
# registered with CTest one by one.
function(leakd_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock leakd_warnings)
  target_compile_definitions(${name} PRIVATE LEAKD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(common)
add_subdirectory(plant)
add_subdirectory(hal)
add_subdirectory(daemon)
