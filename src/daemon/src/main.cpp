// leakd: the real-time leak detection daemon (docs/architecture.md; its command line:
// docs/operations.md "leakd").

#include "leakd/daemon/daemon.hpp"
#include "leakd/daemon/daq_factory.hpp"

int main(int argc, char** argv) {
    return leakd::daemon::leakd_main(argc, argv, leakd::daemon::make_daq);
}
