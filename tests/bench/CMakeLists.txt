add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE leakd_core benchmark::benchmark leakd_warnings)
target_include_directories(bench_engine PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/core)

add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE leakd_plant benchmark::benchmark leakd_warnings)
