// The MQTT publisher with a real broker (issue 16 §5, docs/fleet.md "Tests"): mosquitto started
// by the test on a loopback port; leakd on SimDaq at 50 times the plant's pace. Three pipelines
// seen by one subscriber, the leak on one of them; an alarm raised while the broker is away
// delivered once it is back, with its plant time; the spool outliving a SIGKILL of leakd; the
// last will after a SIGKILL; a pipeline's name that is not one topic level refused.
//
// The outage lasts LEAKD_MQTT_OUTAGE_S seconds: the issue's 60 by default (docs/fleet.md
// "Tests"); shorter by hand when developing.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <signal.h>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd_process.hpp"
#include "mqtt_broker.hpp"

namespace {

using leakd::hil::Broker;
using leakd::hil::json;
using leakd::hil::Leakd;
using leakd::hil::LeakdArgs;
using leakd::hil::MqttMessage;
using leakd::hil::of_kind;
using leakd::hil::read_text;
using leakd::hil::sh;
using leakd::hil::Subscriber;
using leakd::hil::TempDir;
using leakd::hil::wait_for;
using testing::HasSubstr;
using Messages = std::vector<MqttMessage>;
const std::string& src = leakd::hil::source_dir;

using clock_type = std::chrono::steady_clock;

void write_file(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

/// One operating point, a leak at V-1's position at `leak_t_s` (none when 0).
std::string scenario(double speed, int seed, double leak_t_s) {
    std::ostringstream s;
    s << "duration_s: 7200\nseed: " << seed << "\npump:\n  - {t_s: 0, speed: " << speed << "}\n";
    if (leak_t_s > 0)
        s << "leaks:\n  - {t_s: " << leak_t_s
          << ", position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}\n";
    return s.str();
}

/// leakd at 50 times the plant's pace, publishing to the broker as site/pipeline.
LeakdArgs publishing(const TempDir& dir, const std::string& scenario_text, int port,
                     const std::string& site, const std::string& pipeline) {
    write_file(dir / "scenario.yaml", scenario_text);
    return LeakdArgs{.scenario = dir / "scenario.yaml",
                     .simulated_clock = false,
                     .extra = {"--time-scale", "50",
                               "--set",        "mqtt.enabled=true",
                               "--set",        "mqtt.port=" + std::to_string(port),
                               "--set",        "mqtt.host=127.0.0.1",
                               "--set",        "mqtt.site=" + site,
                               "--set",        "mqtt.pipeline=" + pipeline,
                               "--set",        "mqtt.spool_dir=" + (dir / "spool"),
                               "--set",        "mqtt.status_period_s=0.5",
                               "--set",        "mqtt.reconnect_min_s=0.2",
                               "--set",        "mqtt.reconnect_max_s=1"}};
}

double unix_now() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

bool has(const Messages& m, const std::string& kind, const std::string& pipeline) {
    return !of_kind(m, kind, pipeline).empty();
}

/// The last retained-or-live status of a pipeline says online == `online`.
bool status_online(const Messages& m, const std::string& pipeline, bool online) {
    const auto s = of_kind(m, "status", pipeline);
    return !s.empty() && s.back().json.value("online", !online) == online;
}

TEST(MqttFleet, ThreeInstancesOneSubscriberSeesAllAndTheLeak) {
    TempDir bdir;
    Broker broker(bdir.path);
    ASSERT_TRUE(broker.running()) << read_text(broker.log);
    Subscriber sub(broker.port(), "leakd/#");
    ASSERT_TRUE(wait_for([&] { return sub.subscribed(); }, 10));

    TempDir d1, d2, d3;
    Leakd quiet(d1, publishing(d1, scenario(0.86, 1, 0), broker.port(), "plant-a", "quiet"));
    Leakd leaky(d2, publishing(d2, scenario(0.86, 2, 300), broker.port(), "plant-a", "leaky"));
    Leakd third(d3, publishing(d3, scenario(0.80, 3, 0), broker.port(), "plant-b", "third"));
    ASSERT_TRUE(wait_for(
        [&] {
            const auto m = sub.messages();
            for (const char* p : {"quiet", "leaky", "third"})
                if (!has(m, "state", p) || !has(m, "status", p) || !has(m, "estimate", p))
                    return false;
            return has(m, "isolation", "leaky");
        },
        60))
        << read_text(leaky.log);
    const auto m = sub.messages();
    const auto alarms = of_kind(m, "alarm", "leaky");
    ASSERT_FALSE(alarms.empty());
    EXPECT_EQ(alarms.front().topic, "leakd/plant-a/leaky/alarm");
    EXPECT_EQ(alarms.front().json["type"], "alarm");
    EXPECT_EQ(alarms.front().json["site"], "plant-a");
    EXPECT_GT(alarms.front().json["t_s"].get<double>(), 300.0);
    const auto iso = of_kind(m, "isolation", "leaky").front();
    EXPECT_EQ(iso.topic, "leakd/plant-a/leaky/isolation");
    EXPECT_NEAR(iso.json["position_m"].get<double>(), 20.0, 2.5) << iso.payload;
    EXPECT_TRUE(of_kind(m, "alarm", "quiet").empty());
    EXPECT_TRUE(of_kind(m, "alarm", "third").empty());
    EXPECT_EQ(of_kind(m, "estimate", "third").front().topic, "leakd/plant-b/third/estimate");

    // A subscriber that comes later sees every pipeline from the retained messages alone.
    Subscriber late(broker.port(), "leakd/+/+/state");
    ASSERT_TRUE(wait_for(
        [&] {
            const auto l = late.messages();
            return has(l, "state", "quiet") && has(l, "state", "leaky") && has(l, "state", "third");
        },
        10));
    for (const auto& s : late.messages())
        EXPECT_TRUE(s.retained) << s.topic;
    const auto leaky_state = of_kind(late.messages(), "state", "leaky").back().json;
    EXPECT_THAT(leaky_state["state"].get<std::string>(), testing::AnyOf("LEAK", "ISOLATED"));
    EXPECT_EQ(of_kind(late.messages(), "state", "quiet").back().json["state"], "MONITORING");

    // The fleet view (issue 16 §4): every pipeline from the retained messages. A status after
    // the isolation first (they come every 0.5 s).
    ASSERT_TRUE(wait_for(
        [&] {
            const auto st = of_kind(sub.messages(), "status", "leaky");
            return !st.empty() && st.back().json["isolation"].is_object();
        },
        10));
    const std::string fleet =
        std::string(LEAKCTL_BIN) + " fleet --broker 127.0.0.1:" + std::to_string(broker.port());
    auto r = sh(fleet + " --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const json rows = json::parse(r.out);
    ASSERT_EQ(rows.size(), 3u) << r.out;
    EXPECT_EQ(rows[0]["site"], "plant-a");
    EXPECT_EQ(rows[0]["pipeline"], "leaky");
    EXPECT_THAT(rows[0]["state"].get<std::string>(), testing::AnyOf("LEAK", "ISOLATED"));
    EXPECT_TRUE(rows[0]["alarm"].is_object());
    EXPECT_NEAR(rows[0]["isolation"]["position_m"].get<double>(), 20.0, 2.5);
    EXPECT_TRUE(rows[0]["isolation"]["position_ci95_m"].is_number());
    EXPECT_EQ(rows[1]["pipeline"], "quiet");
    EXPECT_EQ(rows[1]["state"], "MONITORING");
    EXPECT_TRUE(rows[1]["alarm"].is_null());
    EXPECT_EQ(rows[2]["site"], "plant-b");
    for (const auto& row : rows) {
        EXPECT_TRUE(row["online"].get<bool>());
        EXPECT_NEAR(row["last_seen_unix"].get<double>(), unix_now(), 10.0);
    }
    r = sh(fleet);
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("(95 %)"));
    EXPECT_THAT(r.out, HasSubstr("third"));
    EXPECT_EQ(sh(std::string(LEAKCTL_BIN) + " fleet --broker 127.0.0.1:" +
                 std::to_string(leakd::hil::free_port()) + " --wait 2")
                  .code,
              3)
        << "no broker there";

    // Stopped cleanly: each says so, retained.
    EXPECT_EQ(quiet.terminate(), 0);
    EXPECT_EQ(leaky.terminate(), 0);
    EXPECT_EQ(third.terminate(), 0);
    EXPECT_TRUE(wait_for(
        [&] {
            const auto a = sub.messages();
            return status_online(a, "quiet", false) && status_online(a, "leaky", false) &&
                   status_online(a, "third", false);
        },
        10));
    EXPECT_EQ(of_kind(sub.messages(), "status", "leaky").back().json["reason"], "stopped");
    EXPECT_THAT(sh(fleet).out, HasSubstr("OFFLINE (stopped)"));
}

TEST(MqttOutage, AnAlarmDuringAnOutageArrivesAfterTheBrokerIsBack) {
    const char* env = std::getenv("LEAKD_MQTT_OUTAGE_S");
    const double outage_s = env ? std::atof(env) : 60.0;
    TempDir bdir, dir;
    Broker broker(bdir.path);
    ASSERT_TRUE(broker.running()) << read_text(broker.log);
    // A persistent session: the broker keeps its QoS 1 messages across its own restart.
    Subscriber sub(broker.port(), "leakd/+/+/+", "outage-test-fleet", false);
    ASSERT_TRUE(wait_for([&] { return sub.subscribed(); }, 10));
    // The leak at 400 s of plant time: 8 s of wall time at x50, within the outage.
    Leakd d(dir, publishing(dir, scenario(0.86, 4, 400), broker.port(), "site", "outage"));
    ASSERT_TRUE(wait_for([&] { return has(sub.messages(), "state", "outage"); }, 20))
        << read_text(d.log);

    broker.stop();
    const auto stopped = clock_type::now();
    ASSERT_TRUE(wait_for(
        [&] {
            const json s = d.status();
            return s.is_object() && s["state"] == "ISOLATED" && s["mqtt"]["spooled"] >= 2 &&
                   !s["mqtt"]["connected"].get<bool>();
        },
        outage_s + 60))
        << d.status().dump() << read_text(d.log);
    const json during = d.status();
    const double alarm_t_s = during["alarm"]["alarm_t_s"].get<double>();
    ASSERT_LT(clock_type::now() - stopped, std::chrono::duration<double>(outage_s))
        << "the alarm came after the outage's end: LEAKD_MQTT_OUTAGE_S is too short";
    std::this_thread::sleep_until(stopped + std::chrono::duration_cast<clock_type::duration>(
                                                std::chrono::duration<double>(outage_s)));
    EXPECT_TRUE(of_kind(sub.messages(), "alarm", "outage").empty());
    const double back_unix = unix_now();
    ASSERT_TRUE(broker.start()) << read_text(broker.log);
    const auto back = clock_type::now();

    ASSERT_TRUE(wait_for(
        [&] {
            const auto m = sub.messages();
            return has(m, "alarm", "outage") && has(m, "isolation", "outage");
        },
        30))
        << read_text(d.log);
    const double delay_s = std::chrono::duration<double>(clock_type::now() - back).count();
    const auto m = sub.messages();
    const auto alarm = of_kind(m, "alarm", "outage").front();
    const auto iso = of_kind(m, "isolation", "outage").front();
    // Its plant time, and the wall time it was raised at (before the broker came back).
    EXPECT_DOUBLE_EQ(alarm.json["t_s"].get<double>(), alarm_t_s);
    EXPECT_LT(alarm.json["unix_time"].get<double>(), back_unix);
    // In order.
    EXPECT_LT(alarm.json["seq"].get<std::uint64_t>(), iso.json["seq"].get<std::uint64_t>());
    std::size_t ia = 0, ii = 0;
    for (std::size_t i = 0; i < m.size(); ++i) {
        if (m[i].payload == alarm.payload) ia = i;
        if (m[i].payload == iso.payload) ii = i;
    }
    EXPECT_LT(ia, ii);
    ASSERT_TRUE(wait_for([&] { return d.status()["mqtt"]["spooled"] == 0; }, 10));
    const json after = d.status()["mqtt"];
    EXPECT_GE(after["delivered"].get<int>(), 2);
    EXPECT_GE(after["connections"].get<int>(), 2);
    EXPECT_GT(after["estimates_dropped"].get<int>(), 0) << "estimates were due during the outage";
    EXPECT_THAT(sh(std::string(LEAKCTL_BIN) + " --socket " + d.socket + " status").out,
                HasSubstr("estimates dropped"));
    std::printf(
        "outage %.1f s; the alarm and isolation raised during it arrived %.2f s after "
        "the broker was back\n",
        outage_s, delay_s);
    EXPECT_EQ(d.terminate(), 0);
}

TEST(MqttRestart, AnAlarmSpooledBeforeASigkillIsDeliveredByTheNextStart) {
    TempDir bdir, dir;
    Broker broker(bdir.path, false);  // away from the start
    auto args = publishing(dir, scenario(0.86, 5, 300), broker.port(), "site", "restart");
    double alarm_t_s = 0;
    {
        Leakd d(dir, args);
        ASSERT_TRUE(wait_for(
            [&] {
                const json s = d.status();
                return s.is_object() && s["alarm"].is_object() && s["mqtt"]["spooled"] >= 1;
            },
            60))
            << read_text(d.log);
        alarm_t_s = d.status()["alarm"]["alarm_t_s"].get<double>();
        EXPECT_EQ(d.signal_and_wait(SIGKILL), 128 + SIGKILL);
    }
    EXPECT_THAT(read_text(dir / "spool/spool"), HasSubstr("site/restart/alarm\t"));
    ASSERT_TRUE(broker.start()) << read_text(broker.log);
    Subscriber sub(broker.port(), "leakd/+/+/alarm");
    ASSERT_TRUE(wait_for([&] { return sub.subscribed(); }, 10));
    // The next start has no leak: the alarm it delivers is the first run's.
    args = publishing(dir, scenario(0.86, 5, 0), broker.port(), "site", "restart");
    Leakd d(dir, args);
    ASSERT_TRUE(wait_for([&] { return has(sub.messages(), "alarm", "restart"); }, 30))
        << read_text(d.log);
    EXPECT_DOUBLE_EQ(of_kind(sub.messages(), "alarm", "restart").front().json["t_s"].get<double>(),
                     alarm_t_s);
    EXPECT_THAT(read_text(d.log), HasSubstr("from an earlier run to deliver"));
    ASSERT_TRUE(wait_for([&] { return d.status()["mqtt"]["spooled"] == 0; }, 10));
    EXPECT_EQ(d.terminate(), 0);
}

TEST(MqttLastWill, SigkillLeavesOfflineRetained) {
    TempDir bdir, dir;
    Broker broker(bdir.path);
    ASSERT_TRUE(broker.running()) << read_text(broker.log);
    Subscriber sub(broker.port(), "leakd/+/+/status");
    Leakd d(dir, publishing(dir, scenario(0.86, 6, 0), broker.port(), "site", "killed"));
    ASSERT_TRUE(wait_for([&] { return status_online(sub.messages(), "killed", true); }, 20))
        << read_text(d.log);
    EXPECT_EQ(d.signal_and_wait(SIGKILL), 128 + SIGKILL);
    ASSERT_TRUE(wait_for([&] { return status_online(sub.messages(), "killed", false); }, 10));
    EXPECT_EQ(of_kind(sub.messages(), "status", "killed").back().json["reason"], "connection lost");
    // Retained: whoever subscribes later sees it too.
    Subscriber late(broker.port(), "leakd/site/killed/status");
    ASSERT_TRUE(wait_for([&] { return !late.messages().empty(); }, 10));
    EXPECT_TRUE(late.messages().front().retained);
    EXPECT_EQ(late.messages().front().json["online"], false);
}

TEST(MqttCheckConfig, ANameThatIsNotOneTopicLevelIsRefused) {
    TempDir dir;
    std::string text = read_text(src + "/config/prototype-sim.yaml");
    // The copy's relative scenario path is the source tree's.
    text = std::regex_replace(text, std::regex("scenario: scenarios/"),
                              "scenario: " + src + "/config/scenarios/");
    for (const std::string bad : {"main/2", "main+", "#"}) {
        write_file(dir / "bad.yaml",
                   text + "mqtt:\n  enabled: true\n  site: north\n  pipeline: \"" + bad + "\"\n");
        const auto r = sh(std::string(LEAKD_BIN) + " --check-config " + (dir / "bad.yaml"));
        EXPECT_EQ(r.code, 2) << r.out;
        const int line = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 4;
        EXPECT_THAT(r.out, HasSubstr(dir / ("bad.yaml:" + std::to_string(line))));
        EXPECT_THAT(r.out, HasSubstr("mqtt.pipeline: '" + bad + "'"));
    }
    write_file(dir / "bad.yaml", text + "mqtt:\n  enabled: true\n  site: \"a/b\"\n  pipeline: p\n");
    EXPECT_THAT(sh(std::string(LEAKD_BIN) + " --check-config " + (dir / "bad.yaml")).out,
                HasSubstr("mqtt.site: 'a/b' contains '/'"));
    write_file(dir / "bad.yaml", text + "mqtt:\n  enabled: true\n  site: north\n");
    EXPECT_THAT(sh(std::string(LEAKD_BIN) + " --check-config " + (dir / "bad.yaml")).out,
                HasSubstr("mqtt.pipeline: is required when mqtt.enabled is true"));
    write_file(dir / "good.yaml",
               text + "mqtt:\n  enabled: true\n  site: north\n  pipeline: main-2\n");
    const auto ok = sh(std::string(LEAKD_BIN) + " --check-config " + (dir / "good.yaml"));
    EXPECT_EQ(ok.code, 0) << ok.out;
}

}  // namespace
