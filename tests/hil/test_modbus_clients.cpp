// SCADA through Modbus TCP, hardware in the loop (issue 15 §5, docs/scada.md): the real leakd on
// SimDaq with the simulated clock, read by the real clients an operator's HMI stands for —
// mbpoll and python3-pymodbus (tests/hil/modbus_client.py) — during a valve test opened through
// a coil: the heartbeat moves, the alarm bit rises, the position agrees with the socket's, an
// acknowledge through a coil is seen on the socket, a write from an address outside the
// allow-list gets an exception and is logged with that address. The clients' output is printed
// (docs/scada.md quotes it).

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "leakd_process.hpp"

using json = nlohmann::json;
using leakd::hil::Leakd;
using leakd::hil::LeakdArgs;
using leakd::hil::Result;
using leakd::hil::sh;
using leakd::hil::TempDir;
using testing::HasSubstr;

namespace {

const std::string client_py = leakd::hil::source_dir + "/tests/hil/modbus_client.py";

/// mbpoll, once (-1), PDU addresses (-0), against leakd's unit 1; `values` to write.
Result mbpoll(int port, const std::string& args, const std::string& values = "") {
    return sh("mbpoll -m tcp -a 1 -0 -1 -p " + std::to_string(port) + " " + args + " 127.0.0.1 " +
              values + " 2>&1");
}

/// The values mbpoll printed ("[17]: \t19.7"), by reference.
std::map<int, double> mbpoll_values(const std::string& out) {
    std::map<int, double> v;
    const std::regex re("\\[([0-9]+)\\]:\\s+(-?[0-9.eE+-]+)");
    for (auto it = std::sregex_iterator(out.begin(), out.end(), re); it != std::sregex_iterator();
         ++it)
        v[std::stoi((*it)[1])] = std::stod((*it)[2]);
    return v;
}

/// modbus_client.py, its JSON line parsed (null when it printed none).
json pymodbus(int port, const std::string& args, const std::string& source = "") {
    const Result r = sh("/usr/bin/python3 " + client_py + " --port " + std::to_string(port) +
                        (source.empty() ? "" : " --source " + source) + " " + args + " 2>&1");
    std::cout << "$ modbus_client.py " << (source.empty() ? "" : "--source " + source + " ") << args
              << "\n"
              << r.out;
    const auto msgs = leakd::hil::messages(r.out);
    return msgs.empty() ? json() : msgs.back();
}

bool tools_present(std::string& why) {
    if (sh("command -v mbpoll").code != 0) {
        why = "mbpoll is not installed (scripts/setup installs it)";
        return false;
    }
    const Result py = sh("/usr/bin/python3 -c 'import pymodbus.client' 2>&1");
    if (py.code != 0) {
        why = "python3-pymodbus is not importable (scripts/setup installs it): " + py.out;
        return false;
    }
    return true;
}

TEST(ModbusClients, ReadDuringAValveTestAckThroughACoilAndAWriteRefused) {
    std::string why;
    if (!tools_present(why)) GTEST_SKIP() << why;
    TempDir dir;
    // Commands from 127.0.0.2 only: pymodbus binds to it, mbpoll (127.0.0.1) cannot.
    Leakd d(dir, LeakdArgs{.scenario = "operator-valve-test.yaml",
                           .extra = {"--set", "modbus.enabled=true", "--set", "modbus.port=0",
                                     "--set", "modbus.allow_commands=true", "--set",
                                     "modbus.allow_from=[127.0.0.2]", "--set",
                                     "modbus.allow_valve_tests=true"}});
    const int port = leakd::hil::logged_modbus_port(d);
    ASSERT_GT(port, 0) << leakd::hil::read_text(d.log);
    ASSERT_EQ(d.ctl("watch --until MONITORING --max-time 60").code, 0);

    // MONITORING, no alarm, and the heartbeat moves between two polls.
    Result r = mbpoll(port, "-t 3 -r 0 -c 3");
    std::cout << "$ mbpoll -m tcp -a 1 -0 -1 -p PORT -t 3 -r 0 -c 3 127.0.0.1\n" << r.out;
    ASSERT_EQ(r.code, 0) << r.out;
    auto v = mbpoll_values(r.out);
    EXPECT_EQ(v[0], 1) << "state MONITORING";
    EXPECT_EQ(static_cast<int>(v[1]) & 1, 0) << "no alarm";
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto v2 = mbpoll_values(mbpoll(port, "-t 3 -r 0 -c 3").out);
    ASSERT_EQ(v2.count(2), 1u);
    EXPECT_NE(v[2], v2.at(2)) << "the heartbeat moves";

    // A watcher on the socket, then the valve test opened through its coil (V-1: coil 8),
    // once the learnt threshold is in force (as in test_leakd_workflow.cpp).
    ASSERT_TRUE(d.wait_plant_time(300.0)) << d.status().dump();
    Result watched;
    std::thread watcher([&] { watched = d.ctl("watch --json --until ISOLATED --max-time 120"); });
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    json w = pymodbus(port, "coil 8 1", "127.0.0.2");
    EXPECT_EQ(w, json({{"ok", true}, {"reply", w.value("reply", "")}})) << w.dump();
    watcher.join();
    ASSERT_EQ(watched.code, 0) << watched.out;
    EXPECT_THAT(leakd::hil::read_text(d.log),
                HasSubstr("valve V-1 open 100 % requested by modbus client 127.0.0.2:"));

    // The alarm bit, ISOLATED, and the position as the socket tells it.
    r = mbpoll(port, "-t 3 -r 0 -c 3");
    std::cout << "$ mbpoll -m tcp -a 1 -0 -1 -p PORT -t 3 -r 0 -c 3 127.0.0.1\n" << r.out;
    v = mbpoll_values(r.out);
    EXPECT_EQ(v[0], 3) << "ISOLATED";
    EXPECT_EQ(static_cast<int>(v[1]) & 1, 1) << "the alarm bit";
    r = mbpoll(port, "-t 1 -r 0 -c 8");  // the discrete inputs
    std::cout << "$ mbpoll ... -t 1 -r 0 -c 8\n" << r.out;
    EXPECT_EQ(mbpoll_values(r.out)[0], 1) << "discrete input 0: the alarm";
    // The socket's status and the Modbus reads are of cycles apart: the simulated clock runs
    // tens to hundreds of plant seconds between them (more under the sanitizers), and early in
    // the isolation the position moves by up to about a metre within its interval meanwhile.
    // So each Modbus read is checked against the socket's position just before and just after
    // it: within 0.5 m of the range the two span. Within one read, float and scaled integer
    // are the same cycle's.
    auto isolation = [&] {
        const json st = d.status();
        EXPECT_TRUE(st["isolation"].is_object()) << st.dump();
        return st["isolation"].is_object() ? st["isolation"] : json::object();
    };
    auto expect_between = [](double value, const json& before, const json& after, const char* key) {
        const double b = before.value(key, 0.0), a = after.value(key, 0.0);
        EXPECT_GE(value, std::min(b, a) - 0.5) << key << ": " << b << " → " << a;
        EXPECT_LE(value, std::max(b, a) + 0.5) << key << ": " << b << " → " << a;
    };
    json before = isolation();
    // The float32 of the position (16) and of the real position (20); 18 is the position's
    // scaled int16 and quality, not a float.
    r = mbpoll(port, "-t 3:float -B -r 16 -c 3");
    std::cout << "$ mbpoll -m tcp -a 1 -0 -1 -p PORT -t 3:float -B -r 16 -c 3 127.0.0.1\n" << r.out;
    v = mbpoll_values(r.out);
    ASSERT_EQ(v.count(16), 1u) << r.out;
    json after = isolation();
    expect_between(v[16], before, after, "position_m");
    EXPECT_NEAR(v[16], 20.0, 2.5) << "V-1 is at 20.0 m (equivalent length)";
    expect_between(v[20], before, after, "position_real_m");
    before = isolation();
    json p = pymodbus(port, "read");
    after = isolation();
    ASSERT_TRUE(p.is_object());
    EXPECT_EQ(p["state"], "ISOLATED");
    EXPECT_TRUE(p["flags"]["alarm"].get<bool>());
    EXPECT_FALSE(p["flags"]["acknowledged"].get<bool>());
    EXPECT_FALSE(p["flags"]["stale"].get<bool>());
    expect_between(p["position_m"]["float"].get<double>(), before, after, "position_m");
    EXPECT_NEAR(p["position_m"]["scaled"].get<double>() / 100.0,
                p["position_m"]["float"].get<double>(), 0.005 + 1e-9);

    // An acknowledge from 127.0.0.1, outside the allow-list: an exception, nothing acknowledged.
    r = mbpoll(port, "-t 0 -r 0", "1");
    std::cout << "$ mbpoll -m tcp -a 1 -0 -1 -p PORT -t 0 -r 0 127.0.0.1 1\n" << r.out;
    EXPECT_NE(r.code, 0);
    EXPECT_THAT(r.out, HasSubstr("Illegal function"));
    json e = pymodbus(port, "coil 0 1");  // pymodbus from 127.0.0.1 too
    EXPECT_EQ(e["exception"], 1) << e.dump();
    EXPECT_FALSE(d.status()["alarm"]["acknowledged"].get<bool>());
    EXPECT_THAT(leakd::hil::read_text(d.log),
                testing::ContainsRegex("ack requested by modbus client 127\\.0\\.0\\.1:[0-9]+ "
                                       "refused: the client's address is not in "
                                       "modbus.allow_from"));

    // From 127.0.0.2: acknowledged, as the socket tells, and as the flags tell.
    json a = pymodbus(port, "coil 0 1", "127.0.0.2");
    EXPECT_TRUE(a.value("ok", false)) << a.dump();
    EXPECT_TRUE(d.status()["alarm"]["acknowledged"].get<bool>());
    EXPECT_THAT(d.ctl("status").out, HasSubstr("acknowledged"));
    p = pymodbus(port, "read");
    EXPECT_TRUE(p["flags"]["acknowledged"].get<bool>());
    EXPECT_THAT(leakd::hil::read_text(d.log),
                testing::ContainsRegex("ack requested by modbus client 127\\.0\\.0\\.2:[0-9]+: "
                                       "done at t = "));
    // Acknowledged twice: the loop refuses, an exception (SERVER DEVICE FAILURE).
    e = pymodbus(port, "coil 0 1", "127.0.0.2");
    EXPECT_EQ(e["exception"], 4) << e.dump();

    // Close V-1 and rearm through the coils: MONITORING again, on the socket.
    EXPECT_TRUE(pymodbus(port, "coil 8 0", "127.0.0.2").value("ok", false));
    EXPECT_TRUE(pymodbus(port, "coil 1 1", "127.0.0.2").value("ok", false));
    EXPECT_EQ(d.ctl("watch --until MONITORING --max-time 60").code, 0);
    EXPECT_TRUE(d.status()["alarm"].is_null());
    EXPECT_EQ(d.terminate(), 0);
}

TEST(ModbusClients, OffByDefaultAndCommandsOffUnlessAllowed) {
    std::string why;
    if (!tools_present(why)) GTEST_SKIP() << why;
    TempDir dir;
    {
        Leakd d(dir, "operator-valve-test.yaml");
        ASSERT_TRUE(std::filesystem::exists(d.socket));
        EXPECT_THAT(leakd::hil::read_text(d.log), testing::Not(HasSubstr("modbus: listening")));
        EXPECT_EQ(d.terminate(), 0);
    }
    TempDir dir2;
    // Enabled, commands not allowed: reads work, every coil write is refused.
    Leakd d(dir2, LeakdArgs{.scenario = "operator-valve-test.yaml",
                            .extra = {"--set", "modbus.enabled=true", "--set", "modbus.port=0",
                                      "--set", "modbus.allow_from=[127.0.0.0/8]"}});
    const int port = leakd::hil::logged_modbus_port(d);
    ASSERT_GT(port, 0);
    ASSERT_EQ(d.ctl("watch --until MONITORING --max-time 60").code, 0);
    EXPECT_EQ(pymodbus(port, "read")["state"], "MONITORING");
    EXPECT_EQ(pymodbus(port, "coil 8 1")["exception"], 1);
    EXPECT_EQ(pymodbus(port, "coil 0 1")["exception"], 1);
    EXPECT_THAT(leakd::hil::read_text(d.log),
                HasSubstr("refused: Modbus commands are not allowed (modbus.allow_commands)"));
    EXPECT_EQ(d.status()["valves"][0]["open_percent"].get<double>(), 0.0);
    EXPECT_EQ(d.terminate(), 0);
}

// A reload (SIGHUP) applies modbus.allow_commands, allow_from and allow_valve_tests at once
// (docs/scada.md): they are in the file, not in --set overrides, which a reload re-applies.
TEST(ModbusClients, AReloadAppliesTheAllowKeysAtOnce) {
    std::string why;
    if (!tools_present(why)) GTEST_SKIP() << why;
    TempDir dir;
    const std::string cfg = dir / "leakd.yaml";
    // prototype-sim.yaml with its scenario path made absolute, and a modbus: section.
    std::string base = leakd::hil::read_text(leakd::hil::source_dir + "/config/prototype-sim.yaml");
    const std::string rel = "scenario: scenarios/";
    if (const auto at = base.find(rel); at != std::string::npos)
        base.replace(at, rel.size(), "scenario: " + leakd::hil::source_dir + "/config/scenarios/");
    auto write = [&](const std::string& modbus) {
        std::ofstream(cfg) << base << "\nmodbus:\n  enabled: true\n  port: 0\n" << modbus;
    };
    write("  allow_commands: false\n  allow_from: [127.0.0.0/8]\n");
    Leakd d(dir, LeakdArgs{.config = cfg, .scenario = "operator-valve-test.yaml"});
    const int port = leakd::hil::logged_modbus_port(d);
    ASSERT_GT(port, 0) << leakd::hil::read_text(d.log);
    ASSERT_EQ(d.ctl("watch --until MONITORING --max-time 60").code, 0);
    auto applied = [&](std::size_t count) {
        return leakd::hil::wait_for(
            [&] {
                const std::string log = leakd::hil::read_text(d.log);
                std::size_t n = 0;
                for (auto at = log.find("applied (valve tests"); at != std::string::npos;
                     at = log.find("applied (valve tests", at + 1))
                    ++n;
                return n >= count;
            },
            20);
    };

    // Commands off: the valve coil is refused.
    EXPECT_EQ(pymodbus(port, "coil 8 1")["exception"], 1);
    EXPECT_EQ(d.status()["valves"][0]["open_percent"].get<double>(), 0.0);

    // Allowed in the file and reloaded: the same write opens V-1.
    write("  allow_commands: true\n  allow_valve_tests: true\n  allow_from: [127.0.0.0/8]\n");
    ASSERT_EQ(::kill(d.pid(), SIGHUP), 0);
    ASSERT_TRUE(applied(1)) << leakd::hil::read_text(d.log);
    EXPECT_TRUE(pymodbus(port, "coil 8 1").value("ok", false));
    EXPECT_TRUE(leakd::hil::wait_for(
        [&] {
            const json st = d.status();
            return st.is_object() && st["valves"][0]["open_percent"].get<double>() > 0.0;
        },
        20))
        << "V-1 did not open";

    // 127.0.0.1 taken off the allow-list and reloaded: refused again, and logged with the address.
    write("  allow_commands: true\n  allow_valve_tests: true\n  allow_from: [127.0.0.2]\n");
    ASSERT_EQ(::kill(d.pid(), SIGHUP), 0);
    ASSERT_TRUE(applied(2)) << leakd::hil::read_text(d.log);
    EXPECT_EQ(pymodbus(port, "coil 8 0")["exception"], 1);
    EXPECT_THAT(leakd::hil::read_text(d.log),
                HasSubstr("the client's address is not in modbus.allow_from"));
    EXPECT_EQ(d.terminate(), 0);
}

}  // namespace
