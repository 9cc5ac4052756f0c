// The operator's workflow, hardware in the loop: the real leakd on SimDaq (the simulated plant
// behind the board's conversion chain) on a simulated clock, driven by the real leakctl, as an
// operator would: wait for MONITORING, open V-1, see the alarm and the isolation near V-1,
// status, ack, close the valve, rearm, MONITORING again. And leakd stopped by SIGTERM in the
// middle of a run: exit 0, socket removed, and its recording replays (leaksim) to the same
// alarm.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <signal.h>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "leakd_process.hpp"

using json = nlohmann::json;
using testing::HasSubstr;

namespace {

using leakd::hil::Leakd;
using leakd::hil::messages;
using leakd::hil::Result;
using leakd::hil::sh;
using leakd::hil::TempDir;
const std::string& src = leakd::hil::source_dir;

TEST(LeakdWorkflow, ValveOpenAlarmIsolationAckCloseRearm) {
    TempDir dir;
    Leakd d(dir, "operator-valve-test.yaml");
    ASSERT_TRUE(std::filesystem::exists(d.socket)) << sh("cat " + d.log).out;

    Result r = d.ctl("watch --until MONITORING --max-time 60");
    ASSERT_EQ(r.code, 0) << r.out;
    // The learnt alarm threshold engages about three minutes of plant time after MONITORING
    // (docs/algorithm.md, "The alarm threshold"); a test valve opened before it is under the
    // conservative default and, once past the learner's delay line, learnt as leak-free. So
    // the valve opens at 300 s of plant time, as an operator would after the start-up (under
    // ASan on a loaded machine 0.5 s of wall time after MONITORING was 145 s: no alarm).
    ASSERT_TRUE(d.wait_plant_time(300.0)) << d.status().dump();
    // A watcher first (the simulated clock is fast: it must listen before the valve opens).
    Result watched;
    std::thread watcher([&] { watched = d.ctl("watch --json --until ISOLATED --max-time 120"); });
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    // The operator opens V-1 (for the longest a test may last: it outlives the isolation).
    r = d.ctl("valve open V-1 --for 900");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("V-1 opening to 100 %"));
    watcher.join();
    r = watched;
    ASSERT_EQ(r.code, 0) << r.out;
    const auto msgs = messages(r.out);
    json alarm, isolation;
    for (const auto& m : msgs) {
        if (m["type"] == "alarm") alarm = m;
        if (m["type"] == "isolation") isolation = m;
    }
    ASSERT_TRUE(alarm.is_object()) << "no alarm event";
    ASSERT_TRUE(isolation.is_object()) << "no isolation event";
    const double position = isolation["position_m"].get<double>();
    EXPECT_NEAR(position, 20.0, 2.5) << "V-1 is at 20.0 m (equivalent length)";

    r = d.ctl("status");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("ISOLATED"));
    EXPECT_THAT(r.out, HasSubstr("not acknowledged"));
    EXPECT_THAT(r.out, HasSubstr("nearest valve V-1"));
    r = d.ctl("status --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const json st = json::parse(r.out);
    EXPECT_EQ(st["state"], "ISOLATED");
    EXPECT_TRUE(st["alarm"].is_object());

    // Another valve may not open while the alarm stands.
    r = d.ctl("valve open V-2");
    EXPECT_EQ(r.code, 1);
    EXPECT_THAT(r.out, HasSubstr("leak alarm is active"));

    EXPECT_EQ(d.ctl("ack").code, 0);
    r = d.ctl("ack");
    EXPECT_EQ(r.code, 1);
    EXPECT_THAT(r.out, HasSubstr("acknowledged already"));
    EXPECT_THAT(d.ctl("status").out, HasSubstr("acknowledged"));
    r = d.ctl("valve close V-1");
    EXPECT_EQ(r.code, 0) << r.out;
    r = d.ctl("rearm");
    EXPECT_EQ(r.code, 0) << r.out;
    r = d.ctl("watch --until MONITORING --max-time 60");
    EXPECT_EQ(r.code, 0) << r.out;
    r = d.ctl("status --json");
    const json after = json::parse(r.out);
    EXPECT_EQ(after["state"], "MONITORING");
    EXPECT_TRUE(after["alarm"].is_null());
    EXPECT_DOUBLE_EQ(after["valves"][0]["open_percent"].get<double>(), 0.0);

    EXPECT_EQ(d.terminate(), 0);
}

TEST(LeakdWorkflow, LeakctlExitCodes) {
    TempDir dir;
    // Not running: exit 3, and the message names the socket.
    Result r = sh(std::string(LEAKCTL_BIN) + " --socket " + (dir / "none.sock") + " status");
    EXPECT_EQ(r.code, 3);
    EXPECT_THAT(r.out, HasSubstr(dir / "none.sock"));
    EXPECT_THAT(r.out, HasSubstr("not running"));
    // Bad usage: exit 2.
    EXPECT_EQ(sh(std::string(LEAKCTL_BIN) + " frobnicate").code, 2);
    EXPECT_EQ(sh(std::string(LEAKCTL_BIN) + " valve open").code, 2);
    EXPECT_EQ(sh(std::string(LEAKCTL_BIN) + " valve open V-1 --percent 150").code, 2);
    EXPECT_EQ(sh(std::string(LEAKCTL_BIN) + " --help").code, 0);
    // leakd answering with an error: exit 1.
    Leakd d(dir, "operator-valve-test.yaml");
    r = d.ctl("valve open V-7");
    EXPECT_EQ(r.code, 1);
    EXPECT_THAT(r.out, HasSubstr("unknown valve"));
    EXPECT_EQ(d.ctl("rearm").code, 1);  // no alarm
    EXPECT_EQ(d.terminate(), 0);
    r = d.ctl("status");
    EXPECT_EQ(r.code, 3);
}

TEST(LeakdWorkflow, CheckConfig) {
    Result r = sh(std::string(LEAKD_BIN) + " --check-config " + src + "/config/prototype.yaml");
    EXPECT_EQ(r.code, 0) << r.out;
    for (const char* s :
         {"N   = 2 reaches", "b   = ", "dt  = Z/(N b)", "Ca  = g A / b", "q_in ", "h_out", "V-1",
          "recording: /var/lib/leakd/", "no temperature inputs: the viscosity is pipe.fluid's"})
        EXPECT_THAT(r.out, HasSubstr(s));
    r = sh(std::string(LEAKD_BIN) + " --check-config " + src + "/config/prototype.yaml" +
           " --set 'daq.inputs.t_in={channel: 4, at_4ma: 0.0, at_20ma: 50.0}'");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("t_in   4    0.25 V/mA    0 degC         50 degC"));
    EXPECT_THAT(r.out, Not(HasSubstr("no temperature inputs")));
    // The grid (docs/algorithm.md, "The grid"): the bench's needs sub-steps; what was chosen.
    r = sh(std::string(LEAKD_BIN) + " --check-config " + src + "/config/examples/whut-bench.yaml");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("N   = 20 reaches (auto)"));
    EXPECT_THAT(r.out, HasSubstr("19 model steps per sample"));
    EXPECT_THAT(r.out, HasSubstr("as used 1368 m/s"));
    TempDir dir;
    std::ofstream(dir / "bad.yaml") << "pipe:\n  length_m: 85.0\n  lenght_m: 1\n";
    r = sh(std::string(LEAKD_BIN) + " --check-config " + (dir / "bad.yaml"));
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.out, HasSubstr(dir / "bad.yaml"));
}

// The optional temperature inputs reach the operator: `leakctl status` has a temperature row
// and the status reply's `measured` their values (docs/protocol.md); without them, neither.
TEST(LeakdWorkflow, TheStatusShowsTheMeasuredTemperatures) {
    TempDir dir;
    Leakd d(dir,
            leakd::hil::LeakdArgs{
                .scenario = leakd::hil::source_dir + "/config/scenarios/instruments/warming.yaml",
                .extra = {"--set", "daq.inputs.t_in={channel: 4, at_4ma: 0.0, at_20ma: 50.0}"}});
    ASSERT_TRUE(d.wait_plant_time(5.0));
    const json st = d.status();
    ASSERT_TRUE(st["measured"]["t_in_c"].is_number()) << st.dump();
    // warming.yaml's water is at 20 degC at the start (the transmitter has its own noise).
    EXPECT_NEAR(st["measured"]["t_in_c"].get<double>(), 20.0, 0.5);
    EXPECT_TRUE(st["measured"]["t_out_c"].is_null());
    EXPECT_THAT(d.ctl("status").out, HasSubstr("temperature"));
    EXPECT_EQ(d.terminate(), 0);
    TempDir plain_dir;
    Leakd plain(plain_dir, "experiment1.yaml");
    ASSERT_TRUE(plain.wait_plant_time(5.0));
    EXPECT_TRUE(plain.status()["measured"]["t_in_c"].is_null());
    EXPECT_THAT(plain.ctl("status").out, Not(HasSubstr("temperature")));
    EXPECT_EQ(plain.terminate(), 0);
}

TEST(LeakdWorkflow, SigtermMidRunExitsCleanlyAndTheRecordingReplaysToTheSameAlarm) {
    TempDir dir;
    Leakd d(dir, "experiment1.yaml");  // a scripted leak at V-1's position at 600 s
    ASSERT_TRUE(std::filesystem::exists(d.socket)) << sh("cat " + d.log).out;
    Result r = d.ctl("watch --until ISOLATED --max-time 120");
    ASSERT_EQ(r.code, 0) << r.out;
    r = d.ctl("status --json");
    ASSERT_EQ(r.code, 0);
    const json st = json::parse(r.out);
    const double alarm_t = st["alarm"]["alarm_t_s"].get<double>();

    EXPECT_EQ(d.terminate(), 0);
    EXPECT_FALSE(std::filesystem::exists(d.socket));
    const std::string log = sh("cat " + d.log).out;
    EXPECT_THAT(log, HasSubstr("valves at their safe values"));
    EXPECT_THAT(log, HasSubstr("closed ("));  // the recording, flushed

    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(dir / "rec"))
        files.push_back(e.path());
    ASSERT_EQ(files.size(), 1u);
    r = sh(std::string(LEAKSIM_BIN) + " replay --config " + src +
           "/config/prototype-sim.yaml --input " + files[0]);
    ASSERT_EQ(r.code, 0) << r.out.substr(0, 2000);
    std::string last = r.out;  // the summary is the last line of standard output
    while (!last.empty() && last.back() == '\n')
        last.pop_back();
    last = last.substr(last.rfind('\n') + 1);
    const json summary = json::parse(last, nullptr, false);
    ASSERT_TRUE(summary.is_object()) << last;
    ASSERT_TRUE(summary["first_alarm_s"].is_number()) << last;
    EXPECT_NEAR(summary["first_alarm_s"].get<double>(), alarm_t, 1e-6) << "the replay's alarm";
}

}  // namespace
