# The fuzz targets' entry points as a library, included by tests/fuzz (the fuzz build) and by
# tests/unit/common (the normal build, whose CTest replays every kept input through them).
if(NOT TARGET leakd_fuzz_entry)
  add_library(leakd_fuzz_entry STATIC ${CMAKE_CURRENT_LIST_DIR}/entry_points.cpp)
  target_include_directories(leakd_fuzz_entry PUBLIC ${CMAKE_CURRENT_LIST_DIR})
  target_compile_definitions(leakd_fuzz_entry PRIVATE LEAKD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(leakd_fuzz_entry PUBLIC leakd_config leakd_scenario leakd_recording leakd_protocol leakd_daemon PRIVATE leakd_warnings)
endif()
