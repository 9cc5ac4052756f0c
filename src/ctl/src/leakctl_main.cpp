// leakctl: the operator's command line for leakd (docs/operations.md "leakctl").
// Exit codes: 0 success; 1 leakd answered with an error (printed), or `watch --until` did not
// see the state in time; 2 bad usage; 3 leakd is not reachable (the message names the socket).

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <signal.h>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "leakd/ctl/connection.hpp"
#include "leakd/ctl/fleet_subscriber.hpp"
#include "leakd/ctl/formatting.hpp"

namespace {

using leakd::protocol::json;
namespace protocol = leakd::protocol;
using leakd::ctl::Connection;
using leakd::ctl::Unreachable;

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) {
    g_interrupted = true;
}

double wall_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

/// Prints a reply's error and gives the exit code.
int reply_code(const json& reply) {
    if (reply.value("ok", false)) return 0;
    std::fprintf(stderr, "leakctl: leakd refused: %s\n",
                 reply.value("error", std::string("(no reason)")).c_str());
    return 1;
}

int do_status(Connection& c, bool as_json, bool histogram, double timeout) {
    const json r = c.request(protocol::StatusCommand{histogram}, timeout);
    if (const int rc = reply_code(r)) return rc;
    const json& s = r["result"];
    if (as_json)
        std::printf("%s\n", s.dump().c_str());
    else
        std::fputs(leakd::ctl::status_table(s).c_str(), stdout);
    return 0;
}

int do_watch(Connection& c, bool as_json, const std::string& until, double max_time,
             double timeout) {
    // About one estimate a wall second: fewer when the clock is simulated (the terminal shows
    // the latest once a second anyway).
    const double period = c.hello().value("sample_period_s", 0.118);
    const bool simulated = c.hello().value("simulated_clock", false);
    const double scale = c.hello().value("time_scale", 1.0);
    const int decimation =
        std::max(1, static_cast<int>(std::lround((simulated ? 10.0 : scale) / period)));
    protocol::SubscribeCommand sub;
    sub.topics = protocol::all_topics & ~protocol::bit(protocol::Topic::log);
    sub.decimation = decimation;
    if (const int rc = reply_code(c.request(sub, timeout))) return rc;

    const double start = wall_s();
    double last_print = -1e300;
    json latest;
    for (;;) {
        if (g_interrupted) return 0;
        if (max_time > 0 && wall_s() - start > max_time) {
            if (!latest.is_null() && !as_json)
                std::printf("%s\n", leakd::ctl::watch_line(latest).c_str());
            std::fprintf(stderr, "leakctl: watch: %s not reached within %g s\n",
                         until.empty() ? "the end" : until.c_str(), max_time);
            return until.empty() ? 0 : 1;
        }
        const auto m = c.next(0.25);
        if (m) {
            const std::string type = m->value("type", "");
            if (as_json) {
                std::printf("%s\n", c.last_line().c_str());
                std::fflush(stdout);
            } else if (type == "estimate") {
                latest = *m;
            } else if (const auto line = leakd::ctl::event_line(*m); !line.empty()) {
                std::printf("%s\n", line.c_str());
                std::fflush(stdout);
            }
            const bool state_msg = type == "state" || type == "estimate";
            if (!until.empty() && state_msg && m->value("state", "") == until) {
                if (!as_json) {
                    if (!latest.is_null())
                        std::printf("%s\n", leakd::ctl::watch_line(latest).c_str());
                    std::printf("leakctl: %s reached at t = %.1f s\n", until.c_str(),
                                m->value("t_s", 0.0));
                }
                return 0;
            }
        }
        if (!as_json && !latest.is_null() && wall_s() - last_print >= 1.0) {
            last_print = wall_s();
            std::printf("%s\n", leakd::ctl::watch_line(latest).c_str());
            std::fflush(stdout);
            latest = json();
        }
    }
}

int do_valve(Connection& c, const std::string& valve, double percent, double duration,
             double timeout) {
    protocol::ValveCommand v;
    v.valve = valve;
    v.open_percent = percent;
    if (duration > 0) v.duration_s = duration;
    const json r = c.request(v, timeout);
    if (const int rc = reply_code(r)) return rc;
    const json& res = r["result"];
    if (percent > 0) {
        std::printf(
            "%s opening to %g %% at t = %.1f s for %g s%s; it closes itself at t = %.1f s\n",
            valve.c_str(), percent, res.value("applied_t_s", 0.0), res.value("duration_s", 0.0),
            res.value("capped", false) ? " (capped by daemon.valve_tests.max_duration_s)" : "",
            res.value("expires_t_s", 0.0));
    } else {
        std::printf("%s closing at t = %.1f s\n", valve == "all" ? "all valves" : valve.c_str(),
                    res.value("applied_t_s", 0.0));
    }
    return 0;
}

int do_simple(Connection& c, const protocol::Command& cmd, const char* done, double timeout) {
    const json r = c.request(cmd, timeout);
    if (const int rc = reply_code(r)) return rc;
    std::printf("%s at t = %.1f s\n", done, r["result"].value("applied_t_s", 0.0));
    return 0;
}

}  // namespace

static int leakctl_main(int argc, char** argv) {
    CLI::App app{"leakctl: talk to leakd (status, live watch, valve tests, alarm ack/rearm)"};
    app.require_subcommand(1);
    std::string socket;
    double timeout = 10.0;
    app.add_option("--socket", socket,
                   "leakd's socket (default $LEAKD_SOCKET or " +
                       std::string(protocol::default_socket_path) + ")");
    std::string instance;
    auto* instance_opt = app.add_option("--instance", instance,
                                        "the instance NAME of leakd@NAME.service: its socket "
                                        "/run/leakd-NAME/leakd.sock");
    app.get_option("--socket")->excludes(instance_opt);
    app.add_option("--timeout", timeout, "seconds to wait for leakd's reply")
        ->check(CLI::PositiveNumber);

    bool as_json = false, histogram = false;
    auto* status = app.add_subcommand("status", "the state, signals, estimates and loop health");
    status->add_flag("--json", as_json, "the status as one JSON object");
    status->add_flag("--histogram", histogram,
                     "include the latency histograms' bins (with --json)");

    bool watch_json = false;
    std::string until;
    double max_time = 0;
    auto* watch = app.add_subcommand("watch", "a line a second and every event; Ctrl-C ends it");
    watch->add_flag("--json", watch_json, "stream the events as JSON lines");
    watch->add_option("--until", until, "exit 0 once the state is this one (e.g. ISOLATED)")
        ->check(CLI::IsMember({"STARTING", "MONITORING", "LEAK", "ISOLATED", "FAULT"}));
    watch
        ->add_option("--max-time", max_time,
                     "give up after this many seconds (exit 1 with --until)")
        ->check(CLI::PositiveNumber);

    auto* valve = app.add_subcommand("valve", "open or close a leak-test valve");
    valve->require_subcommand(1);
    std::string open_name, close_name;
    double percent = 100.0, duration = 0.0;
    auto* vopen = valve->add_subcommand("open", "open a valve for a while (a simulated leak)");
    vopen->add_option("valve", open_name, "the valve, e.g. V-1")->required();
    vopen->add_option("--percent", percent, "opening, 0-100 (default 100)")
        ->check(CLI::Range(0.0, 100.0));
    vopen->add_option("--for", duration, "seconds until it closes itself (default: the config's)")
        ->check(CLI::PositiveNumber);
    auto* vclose = valve->add_subcommand("close", "close a valve, or all of them");
    vclose->add_option("valve", close_name, "the valve, e.g. V-1, or all")->required();

    auto* ack = app.add_subcommand("ack", "acknowledge the leak alarm (it stays raised)");
    auto* rearm =
        app.add_subcommand("rearm", "clear the leak alarm after repair: warm-up, then MONITORING");

    std::string broker;
    bool fleet_json = false;
    leakd::ctl::BrokerOptions fleet_options;
    auto* fleet = app.add_subcommand(
        "fleet", "every pipeline that publishes to an MQTT broker, from its retained messages");
    fleet->add_option("--broker", broker, "HOST[:PORT] (default port 1883)")->required();
    fleet->add_option("--prefix", fleet_options.prefix,
                      "the topics' first level (mqtt.topic_prefix)");
    fleet->add_option("--username", fleet_options.username, "MQTT user name");
    fleet->add_option("--password", fleet_options.password, "MQTT password");
    fleet->add_option("--ca-file", fleet_options.ca_file, "TLS: the broker's CA");
    fleet->add_option("--wait", fleet_options.timeout_s, "seconds to wait for the broker")
        ->check(CLI::PositiveNumber);
    fleet->add_flag("--json", fleet_json, "the pipelines as one JSON array");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }
    if (vopen->parsed() && !(percent > 0)) {
        std::fprintf(stderr, "leakctl: valve open needs --percent above 0 (use valve close)\n");
        return 2;
    }

    if (fleet->parsed()) {
        try {
            leakd::ctl::parse_broker(broker, fleet_options);
        } catch (const std::invalid_argument& e) {
            std::fprintf(stderr, "leakctl: --broker: %s\n", e.what());
            return 2;
        }
        try {
            const auto rows = leakd::ctl::read_fleet(fleet_options).rows();
            const double now =
                std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
                    .count();
            const std::string out = fleet_json ? leakd::ctl::fleet_json(rows).dump(2) + "\n"
                                               : leakd::ctl::fleet_text(rows, now);
            std::fputs(out.c_str(), stdout);
            return 0;
        } catch (const leakd::ctl::BrokerError& e) {
            std::fprintf(stderr, "leakctl: %s\n", e.what());
            return 3;
        }
    }

    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    std::string path;
    try {
        path = instance.empty() ? leakd::ctl::socket_path(socket)
                                : leakd::ctl::instance_socket_path(instance);
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "leakctl: --instance: %s\n", e.what());
        return 2;
    }
    try {
        Connection c(path, timeout);
        if (status->parsed()) return do_status(c, as_json, histogram, timeout);
        if (watch->parsed()) return do_watch(c, watch_json, until, max_time, timeout);
        if (vopen->parsed()) return do_valve(c, open_name, percent, duration, timeout);
        if (vclose->parsed()) return do_valve(c, close_name, 0.0, 0.0, timeout);
        if (ack->parsed())
            return do_simple(c, protocol::AckCommand{}, "alarm acknowledged", timeout);
        if (rearm->parsed())
            return do_simple(c, protocol::RearmCommand{},
                             "alarm re-armed (warm-up, then MONITORING)", timeout);
    } catch (const Unreachable& e) {
        std::fprintf(stderr, "leakctl: %s\n", e.what());
        return 3;
    }
    return 2;
}

int main(int argc, char** argv) {
    // Errors are reported inside with their exit codes; this keeps an unexpected one from
    // ending the process without a message.
    try {
        return leakctl_main(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "leakctl: %s\n", e.what());
    } catch (...) {
        std::fprintf(stderr, "leakctl: unexpected error\n");
    }
    return 1;
}
