cmake_minimum_required(VERSION 3.25)
project(leakd VERSION 0.1.0 DESCRIPTION "Real-time leak detection and isolation for water pipelines"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LEAKD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LEAKD_TSAN "Build with ThreadSanitizer (not with LEAKD_SANITIZE)" OFF)
option(LEAKD_BUILD_TESTS "Build the tests" ON)
option(LEAKD_BUILD_BENCH "Build the benchmarks" ON)
option(LEAKD_FUZZ "Build the libFuzzer targets (clang only)" OFF)

include(GNUInstallDirs)

# Third-party libraries: all of them Debian packages (scripts/setup installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(COMEDI REQUIRED IMPORTED_TARGET comedilib)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
# The MQTT publisher (docs/fleet.md); Debian libmosquitto-dev.
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)

# Warnings are errors in every target of ours (the design card's rule).
add_library(leakd_warnings INTERFACE)
target_compile_options(leakd_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror -Wshadow
                                                -Wnon-virtual-dtor)
if(LEAKD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LEAKD_TSAN)
  if(LEAKD_SANITIZE)
    message(FATAL_ERROR "LEAKD_TSAN and LEAKD_SANITIZE exclude each other (the tsan preset)")
  endif()
  # The real-time thread and the supervisor share the ring, the queues, the parked DAQ's
  # hand-over: ThreadSanitizer checks that they share nothing else.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(LEAKD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LEAKD_FUZZ needs clang (the fuzz preset uses clang-14)")
  endif()
  # Every library is built with coverage for libFuzzer and checked by ASan and UBSan, so that the
  # fuzzers see and stop on what happens inside the parsers; tests/fuzz links libFuzzer itself.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src/core)
add_subdirectory(src/plant)
add_subdirectory(src/config)
add_subdirectory(src/protocol)
add_subdirectory(src/recording)
add_subdirectory(src/scenario)
add_subdirectory(hal)
add_subdirectory(src/daemon)
add_subdirectory(src/ctl)
add_subdirectory(src/sim)
if(LEAKD_FUZZ)
  # Directly, not through tests/: the fuzz preset builds no tests.
  add_subdirectory(tests/fuzz)
endif()

if(LEAKD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# Installation and the .deb (CPack), the unit checks; last, after every program's target.
add_subdirectory(packaging)
