// leakd's command line (docs/operations.md "leakd").

#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "leakd/config/config_error.hpp"
#include "leakd/daemon/daemon.hpp"

namespace leakd::daemon {

int leakd_main(int argc, char** argv, const DaqFactory& factory) {
    CLI::App app{"leakd: real-time leak detection and isolation for a water pipeline"};
    DaemonOptions o;
    std::string check;
    std::string socket, record_dir, scenario;
    auto* config = app.add_option("--config", o.config_path, "the configuration (YAML)");
    auto* check_opt =
        app.add_option("--check-config", check,
                       "validate FILE, print the derived values and the channel map, exit 0 or 2");
    app.add_option("--set", o.set,
                   "override a configuration value: dotted.key=value (repeatable; kept across "
                   "reloads)");
    app.add_option("--socket", socket, "socket path (overrides daemon.socket.path)");
    app.add_option("--record-dir", record_dir, "recording directory (overrides recording.dir)");
    app.add_option("--scenario", scenario,
                   "the sim driver's scenario (overrides daq.sim.scenario)");
    app.add_flag("--no-record", o.no_record, "do not record (recording.enabled: false)");
    auto* simulated = app.add_flag("--simulated-clock", o.simulated_clock,
                                   "do not sleep: plant time advances one period per cycle");
    app.add_option("--time-scale", o.time_scale,
                   "real clock, this many times faster than the plant (demo)")
        ->check(CLI::Range(0.01, 1000.0))
        ->excludes(simulated);
    app.set_version_flag("--version", std::string("leakd ") + LEAKD_VERSION);
    config->excludes(check_opt);
    check_opt->excludes(config);
    try {
        app.parse(argc, argv);
        if (config->count() == 0 && check_opt->count() == 0)
            throw CLI::RequiredError("--config FILE or --check-config FILE");
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }

    if (check_opt->count() > 0) {
        try {
            const auto c = common::load_config(check, o.set);
            std::fputs(describe_config(c).c_str(), stdout);
            return 0;
        } catch (const std::exception& e) {
            std::fprintf(stderr, "leakd: %s\n", e.what());
            return 2;
        }
    }
    if (!socket.empty()) o.socket_path = socket;
    if (!record_dir.empty()) o.record_dir = record_dir;
    if (!scenario.empty()) o.scenario = scenario;
    Daemon d(o, factory);
    return d.run();
}

}  // namespace leakd::daemon
