# leakd_protocol: the socket protocol (docs/protocol.md), newline-delimited JSON shared by leakd
# and leakctl. nlohmann_json and the core's value types only: no Eigen, no YAML, no plant.
add_library(leakd_protocol src/protocol.cpp)
target_include_directories(leakd_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_protocol PUBLIC leakd_core_types nlohmann_json::nlohmann_json
                      PRIVATE leakd_warnings)
