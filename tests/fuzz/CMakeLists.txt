# libFuzzer targets (LEAKD_FUZZ=ON, the `fuzz` preset; scripts/fuzz runs them). The libraries
# they reach are instrumented by the top-level CMakeLists.txt; here libFuzzer's main is added.
include(${CMAKE_CURRENT_SOURCE_DIR}/entry_points.cmake)

foreach(target config config_overrides scenario recording request request_stream)
  add_executable(fuzz_${target} fuzz_main.cpp)
  target_compile_definitions(fuzz_${target} PRIVATE LEAKD_FUZZ_ENTRY=${target})
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${target} PRIVATE leakd_fuzz_entry leakd_warnings)
  # Every driver's keys of `daq:` (fuzz_main.cpp registers them before the first input).
  leakd_register_drivers(fuzz_${target} SETTINGS_ONLY DRIVERS ${LEAKD_DRIVERS})
endforeach()
