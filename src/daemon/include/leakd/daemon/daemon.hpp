#pragma once
// leakd put together: configuration, DAQ (through a factory, so that tests can give it a
// test double), real-time loop and thread, recorder, logging, systemd and the supervisor;
// and leakd's command line (docs/operations.md "leakd"), shared by the real binary and the tests'
// one.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "leakd/config/config.hpp"
#include "leakd/hal/daq.hpp"

namespace leakd::daemon {

/// Builds the DAQ the configuration names (not yet configured).
using DaqFactory = std::function<std::unique_ptr<hal::Daq>(const common::Config&)>;

struct DaemonOptions {
    std::string config_path;
    std::vector<std::string> set;  ///< --set KEY=VALUE overrides, re-applied on every reload
    std::optional<std::string> socket_path;
    std::optional<std::string> record_dir;
    std::optional<std::string> scenario;  ///< overrides daq.sim.scenario (the sim driver)
    bool simulated_clock = false;
    double time_scale = 1.0;  ///< real clock, this many times faster than the plant
    bool no_record = false;
};

class Daemon {
  public:
    Daemon(DaemonOptions options, DaqFactory factory);
    ~Daemon();
    Daemon(const Daemon&) = delete;
    Daemon& operator=(const Daemon&) = delete;

    /// Runs until stopped; returns the exit code: 0 stopped cleanly, 1 the hardware, the
    /// recording directory, the socket or the real-time setup failed (logged), 2 the
    /// configuration is invalid.
    int run();
    /// From any thread (tests): as SIGTERM / SIGHUP.
    void request_stop();
    void request_reload();

  private:
    DaemonOptions options_;
    DaqFactory factory_;
    int control_fd_ = -1;
};

/// leakd's main: parses the command line (CLI11) and runs the daemon, or --check-config.
int leakd_main(int argc, char** argv, const DaqFactory& factory);

/// --check-config's report: the derived values and the channel map.
std::string describe_config(const common::Config& config);

}  // namespace leakd::daemon
