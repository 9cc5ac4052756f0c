#include "leakd/daemon/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <signal.h>
#include <stdexcept>
#include <thread>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include "leakd/config/config_error.hpp"
#include "leakd/daemon/config_fingerprint.hpp"
#include "leakd/daemon/journal_sink.hpp"
#include "leakd/daemon/modbus_sink.hpp"
#include "leakd/daemon/mqtt_sink.hpp"
#include "leakd/daemon/recording_sink.hpp"
#include "leakd/daemon/socket_sink.hpp"
#include "leakd/daemon/status_report.hpp"
#include "leakd/daemon/systemd_sink.hpp"

namespace leakd::daemon {
namespace {

using protocol::json;

constexpr double max_drain_s = 0.005;  // per tick: the socket is served in between

std::vector<std::string> output_names(const RtLoop& loop) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < loop.outputs().count(); ++i)
        names.push_back(loop.outputs().output(i).valve);
    return names;
}

}  // namespace

void apply_overrides(common::Config& config, const Overrides& o) {
    if (o.socket_path) config.daemon.socket.path = *o.socket_path;
    if (o.record_dir) config.recording.dir = *o.record_dir;
}

Supervisor::Supervisor(common::Config config, Overrides overrides, RtLoop& loop, hal::Daq& daq,
                       Logging& logging, int control_fd)
    : config_(std::move(config)),
      overrides_(std::move(overrides)),
      loop_(loop),
      daq_(daq),
      logging_(logging),
      control_fd_(control_fd),
      valves_(output_names(loop)),
      recorder_(config_.recording, valves_, config_.daq.measures_temperature()),
      hub_(config_, events_),
      desk_(config_, loop_, hub_, valves_,
            {[this](bool histograms) { return status(histograms); },
             [this] {
                 return have_latest_ ? latest_.estimate.state : core::EngineState::starting;
             }}) {
    // The outputs: every snapshot goes to each, in this order. A new output is one line here.
    sinks_.push_back(std::make_unique<RecordingSink>(recorder_, [this](bool failing) {
        hub_.broadcast(
            protocol::bit(protocol::Topic::fault), hub_.plant_time(),
            protocol::encode_body(protocol::fault_event("recording", "write_failed", failing)));
    }));
    sinks_.push_back(std::make_unique<SocketSink>(hub_, valves_));
    sinks_.push_back(std::make_unique<JournalSink>(config_, valves_));
    sinks_.push_back(std::make_unique<SystemdSink>(notifier_, loop_, daq_, config_));
    if (config_.mqtt.enabled)
        sinks_.push_back(
            std::make_unique<MqttSink>(config_, valves_, [this] { return status(false); }));
    sinks_.push_back(std::make_unique<ModbusSink>(
        config_, valves_, events_, desk_,
        loop_.options().simulated_clock ? loop_.period_s()
                                        : loop_.period_s() / loop_.options().time_scale));

    start_wall_s_ = monotonic_s();
    running_sections_ = restart_sections(config_.path);
}

Supervisor::~Supervisor() = default;

void Supervisor::open() {
    recorder_.open();
    if (recorder_.enabled()) spdlog::info("recording to {}", recorder_.path());
    hub_.open();
    for (auto& sink : sinks_)
        sink->open();
}

json Supervisor::hello() const {
    json valves = json::array();
    for (const auto& v : valves_)
        valves.push_back(v);
    json topics = json::array();
    for (std::size_t i = 0; i < protocol::topic_count; ++i)
        topics.push_back(std::string(protocol::topic_name(static_cast<protocol::Topic>(i))));
    return protocol::hello_message({{"daemon", "leakd"},
                                    {"daemon_version", LEAKD_VERSION},
                                    {"driver", std::string(daq_.driver())},
                                    {"config", config_.path},
                                    {"sample_period_s", loop_.period_s()},
                                    {"simulated_clock", loop_.options().simulated_clock},
                                    {"time_scale", loop_.options().time_scale},
                                    {"reaches", core::validate(config_.engine).reaches},
                                    {"valves", valves},
                                    {"topics", topics},
                                    {"valve_tests", config_.daemon.valve_tests.allowed},
                                    {"max_line_bytes", config_.daemon.clients.max_line_bytes}});
}

json Supervisor::status(bool histograms) {
    const StatusSources src{config_,        have_latest_ ? &latest_ : nullptr,
                            loop_,          rt_thread_ ? &rt_thread_->setup() : nullptr,
                            daq_,           recorder_,
                            notifier_,      valves_,
                            hub_.count(),   hub_.served(),
                            hub_.dropped(), monotonic_s() - start_wall_s_,
                            hub_.path()};
    json j = status_report(src, histograms);
    for (const auto& sink : sinks_)
        sink->report(j);
    return j;
}

int Supervisor::run() {
    hub_.start([this] { return hello(); },
               [this](ClientConnection& c, const std::string& line) { desk_.handle(c, line); });
    events_.watch_signals({SIGTERM, SIGINT, SIGHUP}, [this](const signalfd_siginfo& si) {
        if (si.ssi_signo == SIGHUP) {
            spdlog::info("SIGHUP from pid {}: reopening files, re-reading {}", si.ssi_pid,
                         config_.path);
            reload();
        } else {
            // sigabbrev_np, not strsignal: thread-safe ("TERM", "INT").
            const char* name = sigabbrev_np(static_cast<int>(si.ssi_signo));
            spdlog::info("SIG{} from pid {}: stopping", name ? name : "?", si.ssi_pid);
            events_.stop();
        }
    });
    // The tick: often enough that the snapshot ring never fills (8192 snapshots) and that
    // events leave within a fraction of a period.
    const double wall_period =
        loop_.options().simulated_clock ? 0.0 : loop_.period_s() / loop_.options().time_scale;
    events_.every(
        loop_.options().simulated_clock ? 0.002 : std::clamp(wall_period / 4, 0.001, 0.02),
        [this] { tick(); });
    if (control_fd_ >= 0)
        events_.watch(control_fd_, [this] {
            std::uint64_t v = 0;
            if (::read(control_fd_, &v, sizeof v) == sizeof v) {
                if (v >= request_reload) reload();
                if ((v & 0xffffffffu) != 0) events_.stop();
            }
        });
    spdlog::info("listening on {} (mode {:04o}{}{})", hub_.path(), config_.daemon.socket.mode,
                 config_.daemon.socket.group.empty() ? "" : ", group ",
                 config_.daemon.socket.group);
    events_.run();
    shutdown();
    return input_error_ ? 1 : 0;
}

// ---- the tick ------------------------------------------------------------------------------

void Supervisor::tick() {
    drain_snapshots();
    desk_.drain_results();

    for (auto& line : logging_.tap() ? logging_.tap()->take() : std::vector<LogLine>{})
        hub_.broadcast(protocol::bit(protocol::Topic::log), hub_.plant_time(),
                       protocol::encode_body(protocol::log_event(line.level, line.message)));
    hub_.flush_all();

    const double now = monotonic_s();
    for (auto& sink : sinks_)
        sink->tick(now);
    // Once a second of plant time: once a wall-clock second at the plant's pace, and as often
    // per cycle with a faster or simulated clock (so that a simulated outage lasts as long in
    // cycles whatever the clock). Counted in the loop's own periods, not the drained
    // snapshots' time, which lags by up to the ring (8192 cycles) with the simulated clock;
    // the simulated loop waits for each attempt (RtLoop::reopen_tried).
    if (loop_.daq_parked() &&
        (loop_.period_index() >= next_reopen_period_ || loop_.waiting_for_reopen())) {
        next_reopen_period_ = loop_.period_index() +
                              static_cast<std::uint64_t>(std::ceil(1.0 / loop_.period_s() - 1e-9));
        reopen_daq();
        loop_.reopen_tried(next_reopen_period_);
    }
    if (loop_.finished() && !events_.stopping()) {
        drain_snapshots();
        spdlog::info("the real-time loop has ended{}", input_error_ ? " on bad input" : "");
        events_.stop();
    }
}

void Supervisor::drain_snapshots() {
    // Bounded in time, not count: with the simulated clock the ring is always full, and the
    // clients' commands must not wait behind it.
    const double until = monotonic_s() + max_drain_s;
    Snapshot s;
    for (std::size_t n = 0; loop_.pop_snapshot(s); ++n) {
        on_snapshot(s);
        if (n % 64 == 63 && monotonic_s() > until) break;
    }
}

void Supervisor::on_snapshot(const Snapshot& s) {
    for (auto& sink : sinks_)
        sink->on_snapshot(s);
    if (s.input_error) input_error_ = true;
    latest_ = s;
    have_latest_ = true;
    hub_.set_plant_time(s.t_s);
}

// ---- reload, DAQ, shutdown -----------------------------------------------------------------

void Supervisor::reload() {
    logging_.reopen(config_.daemon);
    for (auto& sink : sinks_)
        sink->reopen();
    common::Config fresh;
    try {
        fresh = common::load_config(config_.path, overrides_.set);
    } catch (const common::ConfigError& e) {
        spdlog::error("reload: {}; the running configuration stays", e.what());
        return;
    } catch (const std::exception& e) {
        spdlog::error("reload of {}: {}; the running configuration stays", config_.path, e.what());
        return;
    }
    apply_overrides(fresh, overrides_);
    for (const auto& section : changed_sections(running_sections_, restart_sections(config_.path)))
        spdlog::warn("reload: section {} changed; it applies when leakd restarts", section);
    // What applies at once: permissions, limits, logging, recording.
    config_.daemon.operator_group = fresh.daemon.operator_group;
    config_.daemon.valve_tests = fresh.daemon.valve_tests;
    config_.daemon.clients = fresh.daemon.clients;
    config_.daemon.estimate_decimation = fresh.daemon.estimate_decimation;
    config_.daemon.status_period_s = fresh.daemon.status_period_s;
    config_.daemon.log_file = fresh.daemon.log_file;
    config_.daemon.log_level = fresh.daemon.log_level;
    config_.recording = fresh.recording;
    config_.modbus.allow_commands = fresh.modbus.allow_commands;
    config_.modbus.allow_from = fresh.modbus.allow_from;
    config_.modbus.allow_valve_tests = fresh.modbus.allow_valve_tests;
    desk_.reconfigure();
    logging_.reopen(config_.daemon);
    for (auto& sink : sinks_)
        sink->reconfigure(config_);
    spdlog::info("reload: {} applied (valve tests {}, operator group '{}')", config_.path,
                 config_.daemon.valve_tests.allowed ? "allowed" : "not allowed",
                 config_.daemon.operator_group);
}

void Supervisor::reopen_daq() {
    daq_.cycles_unread(loop_.take_unread_cycles());
    try {
        if (!daq_.reopen()) return;
        daq_.activate(loop_.outputs().safe());
    } catch (const std::exception& e) {
        spdlog::warn("DAQ reopen failed: {}", e.what());
        return;
    }
    spdlog::info("DAQ ({}) reopened; the outputs are at their safe values", daq_.driver());
    loop_.unpark();
}

void Supervisor::shutdown() {
    notifier_.stopping("stopping: valves to their safe values");
    // The loop finishes its cycle (the simulated clock's waits for room in the ring: keep
    // draining), then the thread is joined; every sink gets every cycle.
    loop_.stop();
    Snapshot s;
    while (!loop_.finished()) {
        if (loop_.pop_snapshot(s))
            on_snapshot(s);
        else
            std::this_thread::yield();
    }
    if (rt_thread_) rt_thread_->join();
    while (loop_.pop_snapshot(s))
        on_snapshot(s);
    desk_.drain_results();
    // Outputs to their safe values, whoever owned the DAQ last (the loop has ended).
    daq_.deactivate(loop_.outputs().safe());
    spdlog::info("valves at their safe values");
    for (auto& sink : sinks_)
        sink->close();
    hub_.close();
}

}  // namespace leakd::daemon
