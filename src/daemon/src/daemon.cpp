#include "leakd/daemon/daemon.hpp"

#include <cstdio>
#include <signal.h>
#include <stdexcept>
#include <sys/eventfd.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include "leakd/config/config_error.hpp"
#include "leakd/daemon/daq_channel_lock.hpp"
#include "leakd/daemon/logging.hpp"
#include "leakd/daemon/rt_loop.hpp"
#include "leakd/daemon/rt_thread.hpp"
#include "leakd/daemon/supervisor.hpp"
#include "leakd/hal/driver_registry.hpp"

namespace leakd::daemon {

Daemon::Daemon(DaemonOptions options, DaqFactory factory)
    : options_(std::move(options)), factory_(std::move(factory)) {
    control_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
}

Daemon::~Daemon() {
    if (control_fd_ >= 0) ::close(control_fd_);
}

void Daemon::request_stop() {
    const std::uint64_t v = Supervisor::request_stop;
    (void)::write(control_fd_, &v, sizeof v);
}

void Daemon::request_reload() {
    const std::uint64_t v = Supervisor::request_reload;
    (void)::write(control_fd_, &v, sizeof v);
}

int Daemon::run() {
    // Blocked before any thread starts, so that every thread inherits the mask and the
    // signals reach only the supervisor's signalfd (never the real-time thread).
    sigset_t mask;
    sigemptyset(&mask);
    for (int s : {SIGTERM, SIGINT, SIGHUP})
        sigaddset(&mask, s);
    pthread_sigmask(SIG_BLOCK, &mask, nullptr);
    ::signal(SIGPIPE, SIG_IGN);
    // A file-size limit (LimitFSIZE=) must fail the recording's writes (EFBIG, reported), not
    // kill the daemon that drives the valves.
    ::signal(SIGXFSZ, SIG_IGN);

    common::Config config;
    try {
        config = common::load_config(options_.config_path, options_.set);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "leakd: %s\n", e.what());
        return 2;
    }
    const Overrides overrides{options_.socket_path, options_.record_dir, options_.set};
    apply_overrides(config, overrides);
    if (options_.no_record) config.recording.enabled = false;
    if (options_.scenario) {
        const hal::Driver* sim = hal::find_driver("sim");
        if (!sim || !sim->set_input) {
            std::fprintf(stderr, "leakd: --scenario: the sim driver is not linked into leakd\n");
            return 2;
        }
        sim->set_input(config, *options_.scenario);
    }

    auto tap = std::make_shared<LogTap>();
    Logging logging(config.daemon, tap);
    spdlog::info("leakd {} starting: config {}, driver {}, period {} s{}", LEAKD_VERSION,
                 config.path, config.daq.driver, config.engine.sample_period_s,
                 options_.simulated_clock ? ", simulated clock"
                 : options_.time_scale != 1.0
                     ? ", time scale x" + std::to_string(options_.time_scale)
                     : std::string());

    // Declared first, released last: the channels stay ours until the DAQ is closed.
    std::unique_ptr<DaqChannelLock> channel_lock;
    std::unique_ptr<hal::Daq> daq;
    try {
        daq = factory_(config);
        channel_lock = std::make_unique<DaqChannelLock>(
            config.daemon.lock_dir, daq->claims(),
            "pid " + std::to_string(::getpid()) + ", config " + config.path);
        daq->configure();
    } catch (const common::ConfigError& e) {
        spdlog::critical("{}", e.what());
        return 2;
    } catch (const std::exception& e) {
        spdlog::critical("DAQ: {}", e.what());
        return 1;
    }

    RtLoopOptions loop_options;
    loop_options.simulated_clock = options_.simulated_clock;
    loop_options.time_scale = options_.time_scale;
    loop_options.wait_for_reopen = options_.simulated_clock;
    std::unique_ptr<RtLoop> loop;
    try {
        loop = std::make_unique<RtLoop>(config, *daq, loop_options);
        daq->activate(loop->outputs().safe());
    } catch (const std::exception& e) {
        spdlog::critical("{}", e.what());
        daq->deactivate(loop ? loop->outputs().safe() : hal::OutputFrame{});
        return 1;
    }
    spdlog::info("DAQ ({}) configured; outputs at their safe values", daq->driver());

    Supervisor supervisor(config, overrides, *loop, *daq, logging, control_fd_);
    try {
        supervisor.open();
    } catch (const std::exception& e) {
        spdlog::critical("{}", e.what());
        daq->deactivate(loop->outputs().safe());
        return 1;
    }

    RtThread rt(*loop, config.daemon.rt, !options_.simulated_clock);
    const RtSetup& setup = rt.setup();
    for (const auto& p : setup.problems) {
        if (setup.refused)
            spdlog::critical("real time: {}", p);
        else
            spdlog::warn("real time: {}; running with normal scheduling", p);
    }
    if (setup.refused) {
        spdlog::critical(
            "daemon.rt.required is true: refusing to run without real-time "
            "scheduling and locked memory");
        daq->deactivate(loop->outputs().safe());
        return 1;
    }
    if (options_.simulated_clock)
        spdlog::info("simulated clock: the loop runs as fast as it can, normal scheduling");
    else if (setup.fifo)
        spdlog::info("real-time thread: SCHED_FIFO priority {}{}{}", setup.priority,
                     setup.memory_locked ? ", memory locked" : "",
                     setup.affinity ? ", CPU affinity set" : "");
    supervisor.attach(rt);
    const int rc = supervisor.run();
    spdlog::info("leakd stopped (exit {})", rc);
    return rc;
}

}  // namespace leakd::daemon
