# leakd_core: the LDI algorithm. Pure computation on samples: no I/O, no clock, no allocation
# per step. Depends on nothing of ours.
# leakd_core_types: the values the core hands out (Sample, Estimate) and their names, without
# Eigen, so that the protocol and leakctl can speak of them without linking the engine.
add_library(leakd_core_types src/names.cpp)
target_include_directories(leakd_core_types PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_core_types PRIVATE leakd_warnings)

add_library(leakd_core
  src/engine.cpp
  src/engine_config.cpp
  src/leak_free_learner.cpp
  src/steady_state_isolator.cpp
  src/resolution_estimator.cpp
  src/steadiness_detector.cpp
  src/drifting_level_filter.cpp
  src/moc_observer.cpp
  src/pipe_parameters.cpp)
add_library(leakd::core ALIAS leakd_core)
target_include_directories(leakd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_core PUBLIC leakd_core_types Eigen3::Eigen PRIVATE leakd_warnings)
# Every translation unit that includes Eigen checks that it is allowed to allocate, so the
# allocation test can forbid it around step(). The check is one flag test per allocation.
target_compile_definitions(leakd_core PUBLIC EIGEN_RUNTIME_NO_MALLOC)
