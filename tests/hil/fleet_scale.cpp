// The scale of an MQTT fleet on this machine (issue 16 §6, docs/fleet.md "Scale"): N leakd
// instances on SimDaq, on the real clock, each publishing its estimate once a second to one
// local mosquitto, and each with a leak. Prints, per instance, leakd's CPU and the broker's over
// a window of monitoring, the estimates a subscriber receives, and the end-to-end alarm latency:
// the subscriber's receive time minus the alarm's `unix_time` (when leakd's supervisor made it).
// Run by scripts/fleet-scale; not a test (it takes minutes and asserts nothing).
// Usage: fleet_scale N [WINDOW_S]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "leakd_process.hpp"
#include "mqtt_broker.hpp"

namespace {

using leakd::hil::Broker;
using leakd::hil::Leakd;
using leakd::hil::LeakdArgs;
using leakd::hil::of_kind;
using leakd::hil::Subscriber;
using leakd::hil::TempDir;

/// utime + stime of a process, in seconds.
double cpu_s(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(in, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) return 0;
    std::istringstream rest(line.substr(close + 2));
    std::string field;
    double ut = 0, st = 0;
    for (int i = 3; i <= 15 && rest >> field; ++i) {
        if (i == 14) ut = std::atof(field.c_str());
        if (i == 15) st = std::atof(field.c_str());
    }
    return (ut + st) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: fleet_scale N [WINDOW_S]\n");
        return 2;
    }
    const int n = std::atoi(argv[1]);
    const double window_s = argc > 2 ? std::atof(argv[2]) : 30.0;
    // The warm-up is 60 s of plant time (prototype-sim.yaml): the window lies within
    // monitoring, the leak after it. 12 % of the flow: above the threshold leakd uses before it
    // has learnt one (a 10 % leak, docs/algorithm.md), so that it is seen within seconds; the
    // latency measured is the MQTT path's, not the detector's.
    const double window_start_s = 62.0;
    const double leak_t_s = window_start_s + window_s + 5.0;

    TempDir bdir;
    Broker broker(bdir.path);
    if (!broker.running()) {
        std::fprintf(stderr, "fleet_scale: mosquitto did not start\n");
        return 1;
    }
    Subscriber sub(broker.port(), "leakd/#");
    std::vector<std::unique_ptr<TempDir>> dirs;
    std::vector<std::unique_ptr<Leakd>> fleet;
    for (int i = 0; i < n; ++i) {
        dirs.push_back(std::make_unique<TempDir>());
        const TempDir& d = *dirs.back();
        std::ofstream(d / "scenario.yaml")
            << "duration_s: 7200\nseed: " << 100 + i << "\npump:\n  - {t_s: 0, speed: 0.86}\n"
            << "leaks:\n  - {t_s: " << leak_t_s
            << ", position_m: 20.0, flow_m3s: 6.0e-4, opening_s: 30}\n";
        LeakdArgs a{
            .scenario = d / "scenario.yaml",
            .simulated_clock = false,
            .extra = {"--no-record", "--set", "mqtt.enabled=true", "--set", "mqtt.host=127.0.0.1",
                      "--set", "mqtt.port=" + std::to_string(broker.port()), "--set",
                      "mqtt.site=scale", "--set", "mqtt.pipeline=p" + std::to_string(i), "--set",
                      "mqtt.spool_dir=" + (d / "spool"), "--set", "mqtt.estimate_period_s=1"}};
        fleet.push_back(std::make_unique<Leakd>(d, a));
    }
    const double t0 = now_s();
    std::this_thread::sleep_for(std::chrono::duration<double>(window_start_s));
    std::vector<double> leakd0;
    for (const auto& l : fleet)
        leakd0.push_back(cpu_s(l->pid()));
    const double broker0 = cpu_s(broker.pid());
    const std::size_t est0 = of_kind(sub.messages(), "estimate").size();
    const double w0 = now_s();
    std::this_thread::sleep_for(std::chrono::duration<double>(window_s));
    const double w = now_s() - w0;
    double leakd_sum = 0, leakd_max = 0;
    for (std::size_t i = 0; i < fleet.size(); ++i) {
        const double c = (cpu_s(fleet[i]->pid()) - leakd0[i]) / w;
        leakd_sum += c;
        leakd_max = std::max(leakd_max, c);
    }
    const double broker_c = (cpu_s(broker.pid()) - broker0) / w;
    const double est_rate =
        static_cast<double>(of_kind(sub.messages(), "estimate").size() - est0) / w;
    // Every instance's alarm (detection takes some tens of seconds of plant time).
    (void)sub.wait_for(
        [&](const auto& m) { return of_kind(m, "alarm").size() >= static_cast<std::size_t>(n); },
        leak_t_s + 120 - (now_s() - t0));
    std::vector<double> lat;
    for (const auto& m : of_kind(sub.messages(), "alarm"))
        if (m.json.is_object() && m.json["unix_time"].is_number())
            lat.push_back((m.received_unix - m.json["unix_time"].get<double>()) * 1000);
    std::sort(lat.begin(), lat.end());
    const auto pct = [&](double p) {
        return lat.empty() ? -1.0 : lat[static_cast<std::size_t>(p * (lat.size() - 1) + 0.5)];
    };
    std::printf(
        "N %d  window %.0f s  leakd CPU per instance %.2f %% (max %.2f %%)  broker CPU %.2f %% "
        "(%.3f %% per instance)  estimates received %.1f/s  alarms %zu/%d  alarm latency "
        "median %.1f ms, max %.1f ms\n",
        n, w, 100 * leakd_sum / n, 100 * leakd_max, 100 * broker_c, 100 * broker_c / n, est_rate,
        lat.size(), n, pct(0.5), pct(1.0));
    for (auto& l : fleet)
        (void)l->terminate();
    return lat.size() == static_cast<std::size_t>(n) ? 0 : 1;
}
