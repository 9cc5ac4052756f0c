// leakd: the real-time leak detection daemon (docs/architecture.md; its command line:
// docs/operations.md "leakd"), on the drivers it is linked with (leakd_register_drivers in
// src/daemon/CMakeLists.txt).

#include "leakd/daemon/daemon.hpp"
#include "leakd/hal/driver_registry.hpp"

int main(int argc, char** argv) {
    leakd::hal::register_linked_drivers();
    return leakd::daemon::leakd_main(argc, argv, leakd::hal::make_daq);
}
