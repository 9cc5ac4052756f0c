// Fault injection end to end (issue 8 §2, docs/reliability.md §2): the real leakd on SimDaq,
// on the simulated clock unless a case needs the real one, observed through its socket, its
// status reply, its log and its recording.
//
// leakd on the simulated clock runs a plant minute in a few milliseconds, faster than a
// client can connect: each such run makes its first read slow (daq.sim.faults.slow_*, one
// second of wall time) so that the test subscribes before anything happens, and checks that
// it did (the reply's plant time is before the first injected fault).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <signal.h>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd/recording/recording_reader.hpp"
#include "leakd_process.hpp"

namespace {

using leakd::hil::Client;
using leakd::hil::json;
using leakd::hil::Leakd;
using leakd::hil::LeakdArgs;
using leakd::hil::read_text;
using leakd::hil::recordings;
using leakd::hil::Result;
using leakd::hil::sh;
using leakd::hil::TempDir;
using leakd::hil::wait_for;
using testing::HasSubstr;
const std::string& src = leakd::hil::source_dir;

constexpr double period = 0.118;
const std::string sim_config = src + "/config/prototype-sim.yaml";

/// --set options: the first read takes `seconds` of wall time (time to subscribe).
std::vector<std::string> slow_start(double seconds = 1.0) {
    return {"--set", "daq.sim.faults.slow_from_cycle=0",
            "--set", "daq.sim.faults.slow_cycles=1",
            "--set", "daq.sim.faults.slow_read_s=" + std::to_string(seconds)};
}

void write_file(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

/// A scenario at one operating point (pump speed 0.86), with an optional leak at V-1's position.
std::string scenario(double duration_s, double leak_t_s, const std::string& faults = "") {
    std::ostringstream s;
    s << "duration_s: " << duration_s << "\nseed: 1\npump:\n  - {t_s: 0, speed: 0.86}\n";
    if (leak_t_s > 0)
        s << "leaks:\n  - {t_s: " << leak_t_s
          << ", position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}\n";
    if (!faults.empty()) s << "faults:\n" << faults;
    return s.str();
}

/// Subscribes to every topic but `log`, estimates every `decimation` cycles; the reply's t_s.
double subscribe(Client& c, int decimation = 85) {
    const json r = c.request({{"cmd", "subscribe"}, {"decimation", decimation}});
    if (!r.is_object() || !r.value("ok", false)) return INFINITY;
    return r["t_s"].get<double>();
}

/// Reads events until an estimate at or past plant time `t_s`.
bool run_until(Client& c, double t_s, double timeout_s = 60.0) {
    return c.read_until(
        [&](const json& m) { return m["type"] == "estimate" && m["t_s"].get<double>() >= t_s; },
        timeout_s);
}

std::vector<json> of_type(const std::vector<json>& events, const std::string& type) {
    std::vector<json> v;
    for (const auto& e : events)
        if (e["type"] == type) v.push_back(e);
    return v;
}

/// A recording as a table: the header's columns by name, the complete rows as cells.
struct Csv {
    std::map<std::string, std::size_t> col;
    std::vector<std::vector<std::string>> rows;
    bool partial_tail = false;
    [[nodiscard]] const std::string& at(std::size_t r, const std::string& name) const {
        return rows[r][col.at(name)];
    }
    [[nodiscard]] double num(std::size_t r, const std::string& name) const {
        return std::stod(at(r, name));
    }
};

Csv read_csv(const std::string& path) {
    Csv c;
    const auto l = leakd::hil::read_lines(path);
    c.partial_tail = l.partial_tail;
    auto split = [](const std::string& line) {
        std::vector<std::string> cells;
        std::string cell;
        std::istringstream in(line);
        while (std::getline(in, cell, ','))
            cells.push_back(cell);
        if (!line.empty() && line.back() == ',') cells.emplace_back();
        return cells;
    };
    if (l.lines.empty()) return c;
    const auto header = split(l.lines[0]);
    for (std::size_t i = 0; i < header.size(); ++i)
        c.col[header[i]] = i;
    for (std::size_t i = 1; i < l.lines.size(); ++i)
        c.rows.push_back(split(l.lines[i]));
    return c;
}

/// Every row of a recording through common::RecordingReader (what leaksim replay reads);
/// the rows' times, or the reader's error.
struct ReadBack {
    std::vector<double> t;
    std::string error;
    std::size_t truncated_tail = 0;
};

ReadBack read_back(const std::string& path) {
    ReadBack b;
    try {
        leakd::common::RecordingReader reader(path, period);
        leakd::common::RecordingRow row;
        while (reader.next(row))
            b.t.push_back(row.t_s);
        b.truncated_tail = reader.truncated_tail();
    } catch (const std::exception& e) {
        b.error = e.what();
    }
    return b;
}

/// Gaps in a row time series: the number of periods missing in all.
std::uint64_t missing_periods(const std::vector<double>& t) {
    std::uint64_t missing = 0;
    for (std::size_t i = 1; i < t.size(); ++i)
        missing += static_cast<std::uint64_t>(std::llround((t[i] - t[i - 1]) / period)) - 1;
    return missing;
}

/// One line of measured figures for docs/reliability.md §2 (grep "[figures]").
template <typename... A>
void figures(const char* format, A... a) {
    std::printf("[figures] ");
    std::printf(format, a...);
    std::printf("\n");
    std::fflush(stdout);
}

/// The first status reply of a leakd just started (null json if none within 20 s).
json first_status(const Leakd& d) {
    json st;
    (void)wait_for(
        [&] {
            st = d.status();
            return st.is_object();
        },
        20);
    return st;
}

// ---- 1. signal faults ----------------------------------------------------------------------

struct SignalCase {
    std::string kind;
    std::string channel;
};

// What ctest shows for a case (instead of the bytes of the struct).
void PrintTo(const SignalCase& c, std::ostream* os) {
    *os << c.kind << " on " << c.channel;
}

std::string case_name(const testing::TestParamInfo<SignalCase>& i) {
    return i.param.kind + "_" + i.param.channel;
}

std::vector<SignalCase> signal_cases() {
    std::vector<SignalCase> v;
    for (const char* k : {"open_loop", "short", "stuck", "spike", "drift"})
        for (const char* c : {"q_in", "q_out", "h_in", "h_out"})
            v.push_back({k, c});
    return v;
}

class FaultsSignal : public testing::TestWithParam<SignalCase> {};

// The fault once before the leak (120–140 s), the leak at 300 s, the fault again during the
// alarm (380–400 s).
TEST_P(FaultsSignal, BeforeAndDuringALeak) {
    const auto& p = GetParam();
    constexpr double fault1 = 120, fault2 = 380, fault_s = 20, leak = 300, end = 470;
    std::string params;
    if (p.kind == "spike") params = ", interval_s: 1.0";  // a spike surely within 20 s
    // Fast enough to leave the plausible range within about a second (a slow drift within
    // it is a plausible signal: nothing can tell it from the process).
    if (p.kind == "drift") params = p.channel == "h_out" ? ", rate: -0.2" : ", rate: 0.2";
    std::ostringstream f;
    for (double t : {fault1, fault2})
        f << "  - {t_s: " << t << ", channel: " << p.channel << ", kind: " << p.kind
          << ", duration_s: " << fault_s << params << "}\n";
    TempDir dir;
    write_file(dir / "scenario.yaml", scenario(end + 30, leak, f.str()));
    Leakd d(dir, LeakdArgs{.scenario = dir / "scenario.yaml", .extra = slow_start()});
    Client c(d.socket);
    ASSERT_TRUE(c.connected()) << read_text(d.log);
    ASSERT_LT(subscribe(c), fault1) << "subscribed too late: events may have been missed";
    ASSERT_TRUE(run_until(c, end)) << read_text(d.log);
    const json st = d.status();
    ASSERT_TRUE(st.is_object());
    EXPECT_EQ(d.terminate(), 0);

    const auto& ev = c.events();
    // A fault event names the channel, begun within each fault's window, and it ends.
    bool began1 = false, began2 = false;
    json last_fault;
    for (const auto& e : of_type(ev, "fault")) {
        const double t = e["t_s"].get<double>();
        EXPECT_EQ(e["channel"], p.channel) << e.dump();
        if (e["channel"] != p.channel) continue;
        if (e["active"] == true) {
            began1 |= t >= fault1 && t <= fault1 + fault_s + 1;
            began2 |= t >= fault2 && t <= fault2 + fault_s + 1;
            EXPECT_TRUE((t >= fault1 && t <= fault1 + fault_s + 1) ||
                        (t >= fault2 && t <= fault2 + fault_s + 1))
                << "a fault outside the injected windows: " << e.dump();
        }
        last_fault = e;
    }
    EXPECT_TRUE(began1) << "no fault event for " << p.channel << " before the leak";
    EXPECT_TRUE(began2) << "no fault event for " << p.channel << " during the alarm";
    ASSERT_TRUE(last_fault.is_object());
    EXPECT_EQ(last_fault["active"], false) << "the fault never ended: " << last_fault.dump();

    // No alarm from the failed channel; the one alarm comes from the leak, before the second
    // fault, and stays through it.
    const auto alarms = of_type(ev, "alarm");
    ASSERT_EQ(alarms.size(), 1u) << "one alarm, the leak's";
    const double alarm_t = alarms[0]["alarm_t_s"].get<double>();
    EXPECT_GT(alarm_t, leak);
    EXPECT_LT(alarm_t, fault2);
    EXPECT_TRUE(of_type(ev, "rearmed").empty());
    ASSERT_TRUE(st["alarm"].is_object()) << "the alarm was kept";
    EXPECT_DOUBLE_EQ(st["alarm"]["alarm_t_s"].get<double>(), alarm_t);

    // Monitoring resumes after the first fault; after the second the alarm state returns.
    // One-sample spikes are bridged (detector.max_gap_samples): the state need not leave
    // MONITORING or the alarm state at all, and only a run of spikes longer than the bridge is
    // a fault, after which the same holds as for the other kinds.
    bool monitoring_again = false, alarm_state_again = false, faulted1 = false, faulted2 = false;
    for (const auto& e : of_type(ev, "state")) {
        const double t = e["t_s"].get<double>();
        if (e["state"] == "FAULT") (t < leak ? faulted1 : faulted2) = true;
        if (t > fault1 && t < leak && e["state"] == "MONITORING" && e["previous"] == "STARTING")
            monitoring_again = true;
        if (t > fault2) {
            EXPECT_NE(e["state"], "MONITORING") << e.dump();
            EXPECT_NE(e["state"], "STARTING") << e.dump();
            if (e["previous"] == "FAULT" && (e["state"] == "LEAK" || e["state"] == "ISOLATED"))
                alarm_state_again = true;
        }
    }
    const bool bridged = p.kind == "spike";
    if (!bridged) {
        EXPECT_TRUE(faulted1) << "no FAULT state for the first fault";
        EXPECT_TRUE(faulted2) << "no FAULT state for the second fault";
    }
    if (faulted1) {
        EXPECT_TRUE(monitoring_again) << "MONITORING did not resume after the first fault";
    }
    if (faulted2) {
        EXPECT_TRUE(alarm_state_again) << "the alarm state did not return after the second fault";
    }
    EXPECT_THAT(st["state"].get<std::string>(), testing::AnyOf("LEAK", "ISOLATED"));
    figures(
        "signal %s %s: %zu fault events, FAULT state %s/%s, alarm at %.2f s (leak at %.0f s), "
        "final %s",
        p.kind.c_str(), p.channel.c_str(), of_type(ev, "fault").size(), faulted1 ? "yes" : "no",
        faulted2 ? "yes" : "no", alarm_t, leak, st["state"].get<std::string>().c_str());
}

INSTANTIATE_TEST_SUITE_P(EachKindOnEachChannel, FaultsSignal, testing::ValuesIn(signal_cases()),
                         case_name);

// ---- 2. DAQ read errors --------------------------------------------------------------------

struct DaqCase {
    std::string name;
    std::vector<std::string> set;  ///< daq.* overrides
    /// The cycles whose read fails (up to `until`), and where the outputs go safe.
    std::function<bool(std::uint64_t)> fails;
    std::string safe_reason;  ///< "" when the outputs must stay normal
    std::uint64_t first_safe_cycle = 0;
    std::uint64_t last_safe_cycle_max = 0;  ///< the device is back by then
    /// Reads that failed (the loop does not read a parked device: fewer than failed rows).
    std::uint64_t read_failures = 0;
    /// Times the outputs went safe: the burst outlasts the first reopen, which the next read
    /// fails again 5 times.
    int safe_episodes = 0;
};

void PrintTo(const DaqCase& c, std::ostream* os) {
    *os << c.name;
}

std::vector<DaqCase> daq_cases() {
    return {
        {"single",
         {"daq.sim.faults.error_every_n=1701"},
         [](std::uint64_t c) { return c == 1700; },
         "",
         0,
         0,
         1},
        {"every_50th",
         {"daq.sim.faults.error_every_n=50", "daq.sim.faults.errors_from_cycle=1000"},
         [](std::uint64_t c) { return c >= 1000 && (c - 1000) % 50 == 49; },
         "",
         0,
         0,
         (3390 - 1000) / 50},
        // 15 failed reads in a row with daq.failures.max_consecutive = 5: safe at the 5th.
        {"burst",
         {"daq.sim.faults.error_every_n=2000", "daq.sim.faults.error_burst=15",
          "daq.failures.max_consecutive=5"},
         [](std::uint64_t c) { return c >= 1985 && c < 1990; },
         "daq_failures",
         1989,
         1999 + 9,
         5,
         2},
        // 85 cycles = 10 s gone from cycle 1700: safe at once; a reopen is tried every plant
        // second (9 cycles): back within 9 cycles of the device's return.
        {"device_gone_10s",
         {"daq.sim.faults.lost_at_cycle=1700", "daq.sim.faults.lost_for_cycles=85"},
         [](std::uint64_t c) { return c >= 1700 && c < 1785; },
         "device_lost",
         1700,
         1785 + 9,
         1,
         1},
    };
}

class FaultsDaq : public testing::TestWithParam<DaqCase> {};

TEST_P(FaultsDaq, LoopKeepsItsPeriodOutputsSafeAfterTheCountAndRecovery) {
    const auto& p = GetParam();
    constexpr double end = 400;
    TempDir dir;
    write_file(dir / "scenario.yaml", scenario(end + 100, 0));
    LeakdArgs a{.scenario = dir / "scenario.yaml", .extra = slow_start()};
    for (const auto& s : p.set)
        a.extra.insert(a.extra.end(), {"--set", s});
    Leakd d(dir, a);
    Client c(d.socket);
    ASSERT_TRUE(c.connected()) << read_text(d.log);
    ASSERT_LT(subscribe(c), 100.0);
    ASSERT_TRUE(run_until(c, end)) << read_text(d.log);
    const json st = d.status();
    ASSERT_TRUE(st.is_object());
    EXPECT_EQ(d.terminate(), 0);

    const auto files = recordings(d.record_dir);
    ASSERT_EQ(files.size(), 1u);
    const Csv csv = read_csv(files[0]);
    std::uint64_t failed = 0, expected_failed = 0;
    std::int64_t first_safe = -1, last_safe = -1;
    std::string safe_seen;
    std::size_t rows = 0;
    for (std::size_t r = 0; r < csv.rows.size() && csv.num(r, "t_s") < end; ++r, ++rows) {
        const auto cycle = static_cast<std::uint64_t>(std::stoull(csv.at(r, "cycle")));
        // The loop keeps its period: one row per period, in order, whatever the DAQ does.
        ASSERT_EQ(cycle, r) << "row " << r;
        ASSERT_NEAR(csv.num(r, "t_s"), static_cast<double>(r) * period, 1e-9);
        const bool row_failed = csv.at(r, "q_in_status") == "daq_error";
        if (p.safe_reason.empty()) {
            EXPECT_EQ(row_failed, p.fails(cycle)) << "cycle " << cycle;
            expected_failed += p.fails(cycle) ? 1 : 0;
        }
        failed += row_failed ? 1 : 0;
        const std::string& out = csv.at(r, "outputs");
        if (out != "none") {
            if (first_safe < 0) first_safe = static_cast<std::int64_t>(cycle);
            last_safe = static_cast<std::int64_t>(cycle);
            safe_seen = out;
        }
    }
    EXPECT_GT(rows, 3000u);
    EXPECT_GT(failed, 0u);
    if (p.safe_reason.empty()) {
        EXPECT_EQ(failed, expected_failed);
        EXPECT_EQ(first_safe, -1) << "outputs went safe (" << safe_seen << ") below the count";
    } else {
        EXPECT_EQ(safe_seen, p.safe_reason);
        EXPECT_EQ(first_safe, static_cast<std::int64_t>(p.first_safe_cycle));
        EXPECT_GE(last_safe, first_safe);
        EXPECT_LE(last_safe, static_cast<std::int64_t>(p.last_safe_cycle_max))
            << "the daemon did not recover when the device returned";
        EXPECT_GE(st["daq"]["reopens"].get<int>(), 1);
    }
    // Reported: the counters, a fault event for the DAQ when the outputs went safe, and
    // monitoring again at the end.
    EXPECT_GE(st["loop"]["daq_failures"].get<std::uint64_t>(), p.safe_reason.empty() ? failed : 1);
    EXPECT_GE(st["daq"]["read_failures"].get<std::uint64_t>(), p.read_failures);
    int daq_active = 0, daq_inactive = 0;
    for (const auto& e : of_type(c.events(), "fault"))
        if (e["channel"] == "daq") {
            (e["active"] == true ? daq_active : daq_inactive)++;
        }
    EXPECT_EQ(daq_active, p.safe_episodes);
    EXPECT_EQ(daq_inactive, daq_active);
    // Normal outputs at the end, from the recording: the status comes later, and on the
    // simulated clock the loop may be in the next burst by then (cycle 3985 on).
    if (rows > 0) {
        EXPECT_EQ(csv.at(rows - 1, "outputs"), "none");
    }
    // Monitoring at the end, from the recording (the status comes later, and "single" fails
    // again at cycle 3401). A failed read now and then is bridged (detector.max_gap_samples):
    // "single" and "every_50th" never leave MONITORING once in it.
    if (rows > 0) {
        EXPECT_EQ(csv.at(rows - 1, "state"), "MONITORING");
    }
    if (p.safe_reason.empty()) {
        bool monitoring = false;
        for (std::size_t r = 0; r < rows; ++r) {
            const std::string& state = csv.at(r, "state");
            if (state == "MONITORING") monitoring = true;
            if (monitoring) {
                ASSERT_EQ(state, "MONITORING") << "cycle " << r
                                               << ": a failed read now and then "
                                                  "must not stop the detector";
            }
        }
        EXPECT_TRUE(monitoring);
    }
    EXPECT_TRUE(of_type(c.events(), "alarm").empty()) << "no leak in this scenario";
    figures("daq %s: %llu failed rows of %zu, %llu failed reads, safe %lld..%lld, %d episodes",
            p.name.c_str(), static_cast<unsigned long long>(failed), rows,
            static_cast<unsigned long long>(st["daq"]["read_failures"].get<std::uint64_t>()),
            static_cast<long long>(first_safe), static_cast<long long>(last_safe), daq_active);
}

INSTANTIATE_TEST_SUITE_P(ReadErrors, FaultsDaq, testing::ValuesIn(daq_cases()),
                         [](const testing::TestParamInfo<DaqCase>& i) { return i.param.name; });

// ---- 3. clock jump and overrun storm (the real clock) --------------------------------------

/// The wall period at --time-scale 10.
constexpr double wall_period = period / 10;

struct LoopReading {
    std::uint64_t cycle = 0, misses = 0, skipped = 0;
    double uptime = 0;
};

LoopReading reading(const Leakd& d) {
    const json s = d.status();
    if (!s.is_object()) return {};
    return {s["cycle"].get<std::uint64_t>(), s["loop"]["deadline_misses"].get<std::uint64_t>(),
            s["loop"]["skipped_periods"].get<std::uint64_t>(),
            s["daemon"]["uptime_s"].get<double>()};
}

// The loop sleeps to absolute deadlines on CLOCK_MONOTONIC; a jump of CLOCK_REALTIME does not
// reach it (and cannot be made here without CAP_SYS_TIME and disturbing the machine). What it
// can see is its own clock jumping ahead: the process stopped for a second (SIGSTOP, as a
// frozen VM or a stalled bus would hold it) is exactly that. It must count the missed
// periods, skip them, and stay on its original grid of deadlines.
/// The checks of one attempt on the real clock: what failed, empty when all held.
struct Checks {
    std::string failed;
    void expect(bool ok, const std::string& what) {
        if (!ok) failed += (failed.empty() ? "" : "; ") + what;
    }
};

/// Runs `attempt` up to three times until one passes: a run on the real clock at an 11.8 ms
/// period shares this VM with whatever else runs (a compiler, the other tests); its host stalls
/// whole CPUs for 30–200 ms now and then, which a run cannot tell from its own misses. What the
/// loop gets wrong, it gets wrong every time; so one clean attempt in three is the criterion.
void on_the_real_clock(const std::function<Checks()>& attempt) {
    std::vector<std::string> failures;
    for (int i = 0; i < 3; ++i) {
        const Checks c = attempt();
        if (c.failed.empty()) return;
        failures.push_back(c.failed);
    }
    std::string all;
    for (const auto& f : failures)
        all += "\n  attempt: " + f;
    ADD_FAILURE() << "no attempt of three passed:" << all;
}

std::string num(double v) {
    return std::to_string(v);
}

TEST(FaultsClock, JumpAheadIsCountedAndTheScheduleDoesNotDrift) {
    on_the_real_clock([] {
        Checks k;
        TempDir dir;
        write_file(dir / "scenario.yaml", scenario(3600, 0));
        Leakd d(dir, LeakdArgs{.scenario = dir / "scenario.yaml",
                               .simulated_clock = false,
                               .extra = {"--time-scale", "10"}});
        if (!wait_for([&] { return reading(d).cycle > 50; }, 20)) {
            k.expect(false, "leakd did not run: " + read_text(d.log));
            return k;
        }
        const LoopReading before = reading(d);
        k.expect(::kill(d.pid(), SIGSTOP) == 0, "SIGSTOP");
        std::this_thread::sleep_for(std::chrono::milliseconds(1000));
        k.expect(::kill(d.pid(), SIGCONT) == 0, "SIGCONT");
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        const LoopReading after = reading(d);
        const json st = d.status();
        k.expect(d.terminate() == 0, "exit code");

        // Counted: at least one miss, about a second of periods skipped.
        k.expect(after.misses >= before.misses + 1, "no miss counted");
        const double skipped = static_cast<double>(after.skipped - before.skipped);
        k.expect(skipped >= 0.95 / wall_period,
                 "the jump's periods were not skipped: " + num(skipped));
        k.expect(skipped <= 1.5 / wall_period, "too many periods skipped: " + num(skipped));
        // No drift: the period index still counts wall time since the start.
        const double cycles = static_cast<double>(after.cycle - before.cycle);
        const double drift = cycles * wall_period - (after.uptime - before.uptime);
        k.expect(std::abs(drift) <= 4 * wall_period, "drift " + num(drift * 1e3) + " ms");
        // The wake-ups went back to their deadlines (the median is not a period late).
        const double p50 = st["loop"]["wake_latency_us"]["p50"].get<double>();
        k.expect(p50 < wall_period * 1e6 / 2, "wake-up p50 " + num(p50) + " us");
        if (k.failed.empty())
            figures(
                "clock jump: %llu misses, %.0f periods skipped for 1.0 s stopped, drift %.1f ms",
                static_cast<unsigned long long>(after.misses - before.misses), skipped,
                drift * 1e3);
        return k;
    });
}

// 20 reads of 30 ms against an 11.8 ms period: every one overruns.
TEST(FaultsClock, OverrunStormIsCountedOutputsSafeAndTheScheduleDoesNotDrift) {
    on_the_real_clock([] {
        Checks k;
        TempDir dir;
        write_file(dir / "scenario.yaml", scenario(3600, 0));
        Leakd d(dir, LeakdArgs{.scenario = dir / "scenario.yaml",
                               .simulated_clock = false,
                               .extra = {"--time-scale", "10", "--set",
                                         "daq.sim.faults.slow_from_cycle=150", "--set",
                                         "daq.sim.faults.slow_cycles=20", "--set",
                                         "daq.sim.faults.slow_read_s=0.03"}});
        Client c(d.socket);
        if (!c.connected() || subscribe(c, 1000) >= 100 * period) {
            k.expect(false, "no subscription in time: " + read_text(d.log));
            return k;
        }
        const LoopReading before = reading(d);
        k.expect(before.cycle < 150u, "the storm began before the first reading");
        if (!wait_for([&] { return reading(d).cycle > 400; }, 30)) {
            k.expect(false, "leakd did not run on: " + read_text(d.log));
            return k;
        }
        const LoopReading after = reading(d);
        (void)c.read_until([](const json&) { return false; }, 0.2);
        const json st = d.status();
        k.expect(d.terminate() == 0, "exit code");

        const std::uint64_t misses = after.misses - before.misses;
        // A few more than the 20 overruns when the machine is loaded; far more is a miscount.
        k.expect(misses >= 20u && misses <= 40u, "misses " + std::to_string(misses));
        // Each overrun of 30 ms skips 2 periods of 11.8 ms (3 when the wake-up was late too).
        const std::uint64_t skipped = after.skipped - before.skipped;
        k.expect(skipped >= 40u && skipped <= 80u, "skipped " + std::to_string(skipped));
        const double cycles = static_cast<double>(after.cycle - before.cycle);
        const double drift = cycles * wall_period - (after.uptime - before.uptime);
        k.expect(std::abs(drift) <= 4 * wall_period, "drift " + num(drift * 1e3) + " ms");
        // Reported: the outputs went safe after daemon.rt.max_consecutive_misses (5) and came
        // back.
        int active = 0, inactive = 0;
        for (const auto& e : of_type(c.events(), "fault"))
            if (e["channel"] == "daq" && e["kind"] == "deadline_misses") {
                (e["active"] == true ? active : inactive)++;
            }
        k.expect(active >= 1, "outputs never went safe");
        k.expect(inactive == active, "safe episodes that did not end");
        k.expect(st["outputs"] == "normal", "outputs " + st["outputs"].dump());
        if (k.failed.empty())
            figures(
                "overrun storm: %llu misses, %llu periods skipped, drift %.1f ms, safe %d "
                "time(s)",
                static_cast<unsigned long long>(misses), static_cast<unsigned long long>(skipped),
                drift * 1e3, active);
        return k;
    });
}

// ---- 4. recording faults -------------------------------------------------------------------

// The disk full for the recording: a file-size limit (RLIMIT_FSIZE, 1 MiB) set in the child,
// raised later with prlimit(2) as space returning.
TEST(FaultsRecording, DiskFullKeepsDetectingReportsAndResumes) {
    constexpr rlim_t limit = 1 << 20;
    TempDir dir;
    // The 1 MiB are full at about 300 s of plant time, seen at the next flush (300–360 s seen:
    // on the simulated clock a flush period of wall time holds many rows); the leak opens well
    // after, at 1000 s, so that its alarm comes while the recording fails.
    write_file(dir / "scenario.yaml", scenario(3600, 1000));
    Leakd d(dir,
            LeakdArgs{.scenario = dir / "scenario.yaml", .extra = slow_start(), .in_child = [] {
                          const rlimit l{limit, RLIM_INFINITY};
                          ::setrlimit(RLIMIT_FSIZE, &l);
                      }});
    Client c(d.socket);
    ASSERT_TRUE(c.connected()) << read_text(d.log);
    ASSERT_LT(subscribe(c, 100000), 10.0);
    auto recording_fault = [](bool active) {
        return [active](const json& m) {
            return m["type"] == "fault" && m["channel"] == "recording" && m["active"] == active;
        };
    };
    ASSERT_TRUE(c.read_until(recording_fault(true), 30)) << read_text(d.log);
    const double fault_t = c.events().back()["t_s"].get<double>();
    const auto is_alarm = [](const json& m) { return m["type"] == "alarm"; };
    ASSERT_TRUE(c.read_until(is_alarm, 30)) << read_text(d.log);
    const double alarm_t = of_type(c.events(), "alarm").at(0)["alarm_t_s"].get<double>();
    EXPECT_GT(alarm_t, fault_t) << "the alarm must come while the recording fails";
    // The rows buffered meanwhile are bounded: beyond, they are lost and counted.
    json st;
    ASSERT_TRUE(wait_for(
        [&] {
            st = d.status();
            return st.is_object() && st["recording"]["rows_lost"].get<std::uint64_t>() > 0;
        },
        120))
        << st.dump();
    EXPECT_THAT(st["recording"]["error"].get<std::string>(), HasSubstr("File too large"));
    EXPECT_EQ(std::filesystem::file_size(recordings(d.record_dir).at(0)), limit);

    const rlimit unlimited{RLIM_INFINITY, RLIM_INFINITY};
    ASSERT_EQ(::prlimit(d.pid(), RLIMIT_FSIZE, &unlimited, nullptr), 0);
    ASSERT_TRUE(c.read_until(recording_fault(false), 30)) << read_text(d.log);
    st = d.status();
    EXPECT_EQ(st["recording"]["error"], "");
    const auto lost = st["recording"]["rows_lost"].get<std::uint64_t>();
    EXPECT_EQ(d.terminate(), 0);
    EXPECT_THAT(read_text(d.log), HasSubstr("rows are written again"));

    const auto files = recordings(d.record_dir);
    ASSERT_EQ(files.size(), 1u);
    const ReadBack b = read_back(files[0]);
    ASSERT_EQ(b.error, "");
    ASSERT_GT(b.t.size(), limit / 1000);
    EXPECT_EQ(b.truncated_tail, 0u);
    // Every row before the fault is there, in order from the first; the only gap is the rows
    // counted as lost; rows resume after it.
    EXPECT_NEAR(b.t.front(), 0.0, 1e-9);
    std::size_t gaps = 0, gap_at = 0;
    for (std::size_t i = 1; i < b.t.size(); ++i)
        if (std::llround((b.t[i] - b.t[i - 1]) / period) != 1) ++gaps, gap_at = i;
    EXPECT_EQ(gaps, 1u);
    EXPECT_GT(b.t[gap_at - 1], fault_t - 1.0) << "rows before the fault are missing";
    EXPECT_EQ(missing_periods(b.t), lost);
    EXPECT_GT(b.t.size() - gap_at, 10u) << "rows did not resume";
    figures(
        "disk full: fault at %.2f s, alarm at %.2f s, %zu rows kept (to %.2f s), %llu lost, "
        "%zu after (from %.2f s)",
        fault_t, alarm_t, gap_at, b.t[gap_at - 1], static_cast<unsigned long long>(lost),
        b.t.size() - gap_at, b.t[gap_at]);
}

// The recording directory refuses a new file (at the SIGHUP's reopen): chmod 0500, or, as root
// (whom the mode does not stop), the directory moved away and a plain file in its place.
TEST(FaultsRecording, UnwritableDirectoryKeepsTheRowsAndResumesInANewFile) {
    TempDir dir;
    write_file(dir / "scenario.yaml", scenario(3600, 300));
    Leakd d(dir, LeakdArgs{.scenario = dir / "scenario.yaml", .extra = slow_start()});
    Client c(d.socket);
    ASSERT_TRUE(c.connected()) << read_text(d.log);
    ASSERT_LT(subscribe(c, 100000), 10.0);
    ASSERT_TRUE(wait_for(
        [&] {
            const json s = d.status();
            return s.is_object() && s["recording"]["file_bytes"].get<std::uint64_t>() > 0;
        },
        30));
    const bool root = ::geteuid() == 0;
    const std::string rec = d.record_dir, moved = dir / "rec.moved";
    if (root) {
        std::filesystem::rename(rec, moved);
        write_file(rec, "not a directory\n");
    } else {
        std::filesystem::permissions(rec, std::filesystem::perms(0500));
    }
    ASSERT_EQ(::kill(d.pid(), SIGHUP), 0);
    auto recording_fault = [](bool active) {
        return [active](const json& m) {
            return m["type"] == "fault" && m["channel"] == "recording" && m["active"] == active;
        };
    };
    ASSERT_TRUE(c.read_until(recording_fault(true), 30)) << read_text(d.log);
    const json failing = d.status();
    EXPECT_THAT(failing["recording"]["error"].get<std::string>(), HasSubstr("cannot be created"));
    if (root) {
        std::filesystem::remove(rec);
        std::filesystem::rename(moved, rec);
    } else {
        std::filesystem::permissions(rec, std::filesystem::perms(0700));
    }
    ASSERT_TRUE(c.read_until(recording_fault(false), 30)) << read_text(d.log);
    if (of_type(c.events(), "alarm").empty()) {
        EXPECT_TRUE(c.read_until([](const json& m) { return m["type"] == "alarm"; }, 30))
            << "detection went on";
    }
    const json st = d.status();
    EXPECT_EQ(st["recording"]["rows_lost"], 0);
    EXPECT_EQ(d.terminate(), 0);

    const auto files = recordings(rec);
    ASSERT_EQ(files.size(), 2u);
    const ReadBack first = read_back(files[0]), second = read_back(files[1]);
    ASSERT_EQ(first.error, "");
    ASSERT_EQ(second.error, "");
    ASSERT_FALSE(first.t.empty());
    ASSERT_FALSE(second.t.empty());
    EXPECT_NEAR(first.t.front(), 0.0, 1e-9);
    EXPECT_EQ(missing_periods(first.t), 0u);
    EXPECT_EQ(missing_periods(second.t), 0u);
    // The new file takes up where the old one ended: no row lost across the fault.
    EXPECT_NEAR(second.t.front() - first.t.back(), period, 1e-9);
    figures("unwritable dir (%s): %zu rows in the first file, %zu in the second, 0 lost",
            root ? "root: a file in its place" : "chmod 0500", first.t.size(), second.t.size());
}

// ---- 5. SIGKILL and restart ----------------------------------------------------------------

TEST(FaultsRestart, SigkillMidRunLeavesAReplayableRecordingAndRestartsCleanly) {
    TempDir dir;
    write_file(dir / "scenario.yaml", scenario(3600, 300));
    double alarm_t = 0;
    std::string first_file;
    std::uintmax_t first_size = 0;
    {
        Leakd d(dir, LeakdArgs{.scenario = dir / "scenario.yaml"});
        json st;
        // Well past the alarm, so that the flushed part of the recording holds it.
        ASSERT_TRUE(wait_for(
            [&] {
                st = d.status();
                return st.is_object() && st["t_s"].get<double>() > 700;
            },
            60))
            << read_text(d.log);
        ASSERT_TRUE(st["alarm"].is_object());
        alarm_t = st["alarm"]["alarm_t_s"].get<double>();
        EXPECT_EQ(d.signal_and_wait(SIGKILL), 128 + SIGKILL);
        EXPECT_TRUE(std::filesystem::exists(d.socket)) << "a SIGKILL leaves the socket behind";
        const auto files = recordings(d.record_dir);
        ASSERT_EQ(files.size(), 1u);
        first_file = files[0];
        first_size = std::filesystem::file_size(first_file);
    }
    // Intact up to the last flush: every complete row reads back, in order, none missing.
    const ReadBack b = read_back(first_file);
    ASSERT_EQ(b.error, "");
    ASSERT_GT(b.t.size(), 300 / period);
    EXPECT_EQ(missing_periods(b.t), 0u);
    Result r =
        sh(std::string(LEAKSIM_BIN) + " replay --config " + sim_config + " --input " + first_file);
    ASSERT_EQ(r.code, 0) << r.out.substr(0, 2000);
    std::string last = r.out;
    while (!last.empty() && last.back() == '\n')
        last.pop_back();
    const json summary = json::parse(last.substr(last.rfind('\n') + 1), nullptr, false);
    ASSERT_TRUE(summary.is_object()) << last;
    ASSERT_TRUE(summary["first_alarm_s"].is_number()) << last;
    EXPECT_NEAR(summary["first_alarm_s"].get<double>(), alarm_t, 1e-6);
    figures("sigkill: %zu rows intact to %.2f s, truncated tail line %zu, replay alarm %.2f s",
            b.t.size(), b.t.back(), b.truncated_tail, summary["first_alarm_s"].get<double>());

    // The restart: the stale socket replaced, a new recording, the old one untouched.
    Leakd d2(dir, LeakdArgs{.scenario = dir / "scenario.yaml"});
    json st = first_status(d2);
    ASSERT_TRUE(st.is_object()) << read_text(d2.log);
    EXPECT_EQ(st["daemon"]["pid"].get<long>(), static_cast<long>(d2.pid()));
    EXPECT_THAT(read_text(d2.log), HasSubstr("listening on"));
    ASSERT_TRUE(wait_for([&] { return recordings(d2.record_dir).size() == 2; }, 10));
    EXPECT_EQ(std::filesystem::file_size(first_file), first_size);
    EXPECT_EQ(d2.terminate(), 0);
    EXPECT_FALSE(std::filesystem::exists(d2.socket));
}

// ---- 6. configuration errors ---------------------------------------------------------------

/// prototype-sim.yaml, its scenario path made absolute (the copy is in a temporary directory).
std::string sim_text() {
    std::string text = read_text(sim_config);
    const std::string rel = "scenario: scenarios/";
    if (const auto at = text.find(rel); at != std::string::npos)
        text.replace(at, rel.size(), "scenario: " + src + "/config/scenarios/");
    return text;
}

/// sim_text() with `from` replaced by `to` (once); the line of the change (1-based).
std::pair<std::string, int> edited_config(const std::string& from, const std::string& to) {
    std::string text = sim_text();
    const auto at = text.find(from);
    if (at == std::string::npos) return {"", 0};
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
    text.replace(at, from.size(), to);
    return {text, line};
}

TEST(FaultsConfig, ErrorsAtStartNameFileLineAndKeyAndExit2) {
    struct Case {
        std::string from, to, key;
        int line_offset;  ///< of the error from the edited line
    };
    const std::vector<Case> cases = {
        {"filter_alpha: 0.95", "filter_alpha: 0.95\n  filter_beta: 1", "filter_beta", 1},
        {"filter_alpha: 0.95", "filter_alpa: 0.95", "filter_alpha", -2},  // missing: its section
        {"sample_period_s: 0.118", "sample_period_s: fast", "sample_period_s", 0},
        {"reaches: 2 ", "reaches: 0 ", "reaches", 0},  // out of range
        {"lambda: 0.99", "lambda: [0.99", "", 0},      // YAML syntax
    };
    TempDir dir;
    for (const auto& k : cases) {
        const auto [text, line] = edited_config(k.from, k.to);
        ASSERT_GT(line, 0) << k.from;
        write_file(dir / "bad.yaml", text);
        const std::string where = dir / "bad.yaml:";
        Result r = sh(std::string(LEAKD_BIN) + " --config " + (dir / "bad.yaml") +
                      " --simulated-clock --socket " + (dir / "s.sock") + " --record-dir " +
                      (dir / "rec"));
        EXPECT_EQ(r.code, 2) << k.to << ": " << r.out;
        if (k.key.empty()) {
            EXPECT_THAT(r.out, HasSubstr(where)) << r.out;  // the parser's line may differ
        } else {
            EXPECT_THAT(r.out, HasSubstr(where + std::to_string(line + k.line_offset) + ":"))
                << r.out;
            EXPECT_THAT(r.out, HasSubstr(k.key)) << r.out;
        }
        EXPECT_FALSE(std::filesystem::exists(dir / "s.sock"));
        r = sh(std::string(LEAKD_BIN) + " --check-config " + (dir / "bad.yaml"));
        EXPECT_EQ(r.code, 2) << r.out;
    }
    // A --set override is checked as the file is.
    Result r = sh(std::string(LEAKD_BIN) + " --config " + sim_config +
                  " --set detector.reaches=0 --simulated-clock --socket " + (dir / "s.sock") +
                  " --record-dir " + (dir / "rec"));
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_THAT(r.out, HasSubstr("detector.reaches"));
}

TEST(FaultsConfig, BadReloadKeepsTheRunningConfiguration) {
    TempDir dir;
    const std::string cfg = dir / "leakd.yaml";
    write_file(cfg, sim_text());
    Leakd d(dir, LeakdArgs{.config = cfg, .scenario = "experiment1.yaml"});
    json st = first_status(d);
    ASSERT_TRUE(st.is_object()) << read_text(d.log);
    ASSERT_EQ(st["valve_tests"]["allowed"], true);
    const auto cycles0 = st["loop"]["cycles"].get<std::uint64_t>();

    // Invalid: valve tests turned off, and an unknown key further down.
    auto [bad, line] = edited_config("allowed: true", "allowed: false");
    ASSERT_GT(line, 0);
    bad.insert(bad.find("\nrecording:") + 1, "daemon_extra: 1\n");
    const int bad_line =
        1 + static_cast<int>(std::count(
                bad.begin(), bad.begin() + static_cast<long>(bad.find("daemon_extra")), '\n'));
    write_file(cfg, bad);
    ASSERT_EQ(::kill(d.pid(), SIGHUP), 0);
    ASSERT_TRUE(wait_for(
        [&] {
            return read_text(d.log).find("the running configuration stays") != std::string::npos;
        },
        20))
        << read_text(d.log);
    const std::string log = read_text(d.log);
    EXPECT_THAT(log, HasSubstr(cfg + ":" + std::to_string(bad_line) + ":"));
    EXPECT_THAT(log, HasSubstr("daemon_extra"));
    st = d.status();
    ASSERT_TRUE(st.is_object()) << "leakd answers after the bad reload";
    EXPECT_EQ(st["valve_tests"]["allowed"], true) << "the running configuration stays";
    EXPECT_GT(st["loop"]["cycles"].get<std::uint64_t>(), cycles0) << "and the loop runs on";

    // The same change without the error applies: the check above could fail.
    write_file(cfg, edited_config("allowed: true", "allowed: false").first);
    ASSERT_EQ(::kill(d.pid(), SIGHUP), 0);
    ASSERT_TRUE(wait_for(
        [&] {
            st = d.status();
            return st.is_object() && st["valve_tests"]["allowed"] == false;
        },
        20))
        << read_text(d.log);
    EXPECT_THAT(read_text(d.log), HasSubstr("applied (valve tests not allowed"));
    EXPECT_EQ(d.terminate(), 0);
}

}  // namespace
