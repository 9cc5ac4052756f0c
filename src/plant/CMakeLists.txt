# leakd_plant: the simulated pipeline, an independent fine-grid MOC model with its pump,
# outlet, leaks, valves and instruments (docs/plant.md). Depends on nothing of ours.
# leakd_plant_types: the plant's configuration as plain values (plant_config.hpp, scenario.hpp,
# water.hpp's limits), header-only, for the configuration's `plant:` section without the model.
add_library(leakd_plant_types INTERFACE)
target_include_directories(leakd_plant_types INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_library(leakd_plant
  src/friction_table.cpp
  src/grid.cpp
  src/instrument.cpp
  src/names.cpp
  src/plant.cpp
  src/steady_state.cpp
  src/validate.cpp
  src/water.cpp)
add_library(leakd::plant ALIAS leakd_plant)
target_include_directories(leakd_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_plant PUBLIC leakd_plant_types PRIVATE leakd_warnings)
