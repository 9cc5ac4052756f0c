# leakctl. leakd_ctl holds the connection and the formatting, so that tests use them.
add_library(leakd_ctl src/connection.cpp src/fleet.cpp src/formatting.cpp)
target_include_directories(leakd_ctl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_ctl PUBLIC leakd_protocol PRIVATE leakd_warnings)

# `leakctl fleet` (docs/fleet.md): the table from a broker's retained messages (pure, in
# leakd_ctl) and the subscriber on libmosquitto (leakd_ctl_fleet).
add_library(leakd_ctl_fleet src/fleet_subscriber.cpp)
target_include_directories(leakd_ctl_fleet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(leakd_ctl_fleet PUBLIC leakd_ctl PRIVATE PkgConfig::MOSQUITTO leakd_warnings)

add_executable(leakctl src/leakctl_main.cpp)
target_link_libraries(leakctl PRIVATE leakd_ctl leakd_ctl_fleet CLI11::CLI11 leakd_warnings)
install(TARGETS leakctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
