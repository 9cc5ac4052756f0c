// The main of the test binaries that read configurations: every driver's keys of `daq:` known
// (leakd_register_drivers(... SETTINGS_ONLY) in tests/unit/CMakeLists.txt), then GoogleTest.

#include <gtest/gtest.h>

#include "leakd/hal/driver_registry.hpp"

int main(int argc, char** argv) {
    leakd::hal::register_linked_drivers();
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
