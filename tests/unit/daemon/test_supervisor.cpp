// The supervisor on the socket, with leakd in-process on the FakeDaq: the protocol as a client
// sees it, valve commands and their rules, peer credentials, reloads, shutdown, and abuse
// (many clients, a client that never reads, garbage, 1 MiB lines, connect storms) that must
// not stop others being served nor make the loop miss a deadline.

#include <atomic>
#include <cstring>
#include <filesystem>
#include <grp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "daemon_test_support.hpp"

using namespace leakd;
using protocol::json;
using test::LineClient;
using test::RunningDaemon;
using test::TempDir;
using testing::HasSubstr;

namespace {

/// The prototype, with a short warm-up so that the tests reach MONITORING quickly, and no
/// recording unless a test turns it on (the simulated clock records fast and much).
std::string quick_config(const TempDir& dir, const std::function<void(YAML::Node&)>& more = {}) {
    return test::write_config(dir, [&](YAML::Node& root) {
        root["recording"]["enabled"] = false;
        root["detector"]["startup_s"] = 5.0;
        root["detector"]["isolation"]["settle_s"] = 2.0;
        root["detector"]["isolation"]["window_samples"] = 20;
        if (more) more(root);
    });
}

json status_of(LineClient& c) {
    const json r = c.request(R"({"cmd":"status","id":"s"})");
    EXPECT_TRUE(r.is_object() && r.value("ok", false)) << r.dump();
    return r.is_object() ? r.value("result", json::object()) : json::object();
}

bool wait_state(LineClient& c, const std::string& state, double timeout_s = 30.0) {
    return test::eventually([&] { return status_of(c).value("state", "") == state; }, timeout_s);
}

TEST(Supervisor, HelloThenOneReplyPerCommandAndGarbageIsAnswered) {
    TempDir dir;
    RunningDaemon d(test::options(dir, quick_config(dir)));
    LineClient c(dir / "leakd.sock");
    ASSERT_TRUE(c.connected());
    const auto hello = protocol::parse_message(c.line());
    ASSERT_TRUE(hello);
    EXPECT_EQ((*hello)["type"], "hello");
    EXPECT_EQ((*hello)["version"], 1);
    EXPECT_EQ((*hello)["seq"], 1);
    EXPECT_TRUE(hello->contains("t_s"));
    EXPECT_EQ((*hello)["valves"], json({"V-1", "V-2"}));

    const json st = status_of(c);
    for (const char* k : {"state", "measured", "estimated", "detector", "signals", "valves", "loop",
                          "recording", "clients", "daemon"})
        EXPECT_TRUE(st.contains(k)) << k;
    EXPECT_TRUE(st["loop"]["wake_latency_us"].contains("p999"));

    c.send("this is not json\n");
    json r = c.next("reply");
    EXPECT_EQ(r["ok"], false);
    EXPECT_TRUE(r["id"].is_null());
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("not JSON"));
    r = c.request(R"({"cmd":"launch","id":99})");
    EXPECT_EQ(r["id"], 99);
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("unknown command"));
    // Still served after the garbage, seq still counting up.
    const json again = c.request(R"({"cmd":"status","id":2})");
    EXPECT_EQ(again["ok"], true);
    EXPECT_GT(again["seq"].get<int>(), 3);
    EXPECT_EQ(d.stop(), 0);
}

TEST(Supervisor, SubscriptionsDeliverDecimatedEstimatesAndTheCurrentState) {
    TempDir dir;
    RunningDaemon d(test::options(dir, quick_config(dir)));
    LineClient c(dir / "leakd.sock");
    (void)c.line();
    const json r =
        c.request(R"({"cmd":"subscribe","topics":["estimate","state"],"decimation":10,"id":1})");
    ASSERT_EQ(r["ok"], true) << r.dump();
    EXPECT_EQ(r["result"]["decimation"], 10);
    const json st = c.next("state");
    ASSERT_TRUE(st.is_object());
    EXPECT_EQ(st["reason"], "subscribed");
    for (int i = 0; i < 5; ++i) {
        const json e = c.next("estimate");
        ASSERT_TRUE(e.is_object());
        EXPECT_EQ(e["k"].get<std::uint64_t>() % 10, 0u);
        EXPECT_TRUE(e.contains("raw"));
        EXPECT_TRUE(e["raw"].contains("q_in_ma"));
        EXPECT_TRUE(e.contains("valves"));
    }
    EXPECT_EQ(c.request(R"({"cmd":"unsubscribe","id":2})")["ok"], true);
}

TEST(Supervisor, TheValveWorkflowOnTheTestDouble) {
    TempDir dir;
    RunningDaemon d(test::options(dir, quick_config(dir)));
    LineClient c(dir / "leakd.sock");
    (void)c.line();
    // Too early: the warm-up is not over (or already over on a fast machine).
    ASSERT_TRUE(wait_state(c, "MONITORING"));
    // The leak is opened once the learnt threshold is in use (about 3 minutes of plant time):
    // against the conservative default (Φ of a 10 % leak) it would raise no alarm. The
    // simulated clock does not wait for commands, so on a slow run (TSan) the command would
    // otherwise land within the first seconds of plant time.
    ASSERT_TRUE(test::eventually(
        [&] {
            const json st = status_of(c);
            const json a = st.value("detector", json::object()).value("threshold", json());
            return a.is_number() && a.get<double>() > -1e-7;
        },
        120.0));
    ASSERT_EQ(c.request(R"({"cmd":"subscribe","topics":["alarm","valve","state"],"id":0})")["ok"],
              true);
    json r =
        c.request(R"({"cmd":"valve","valve":"V-1","open_percent":100,"duration_s":2000,"id":1})");
    ASSERT_EQ(r["ok"], true) << r.dump();
    EXPECT_DOUBLE_EQ(r["result"]["duration_s"].get<double>(), 900.0);  // capped by the config
    EXPECT_EQ(r["result"]["capped"], true);
    EXPECT_TRUE(r["result"]["expires_t_s"].is_number());
    const json v = c.next("valve");
    ASSERT_TRUE(v.is_object());
    EXPECT_EQ(v["valve"], "V-1");
    EXPECT_EQ(v["reason"], "command");
    const json alarm = c.next("alarm", 30);
    ASSERT_TRUE(alarm.is_object()) << "no alarm";
    EXPECT_TRUE(alarm["friction_frozen"].is_number());
    r = c.request(R"({"cmd":"valve","valve":"V-2","open_percent":100,"id":2})");
    EXPECT_EQ(r["ok"], false);
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("leak alarm is active"));
    EXPECT_EQ(c.request(R"({"cmd":"ack","id":3})")["ok"], true);
    EXPECT_EQ(c.next("acknowledged").is_object(), true);
    r = c.request(R"({"cmd":"ack","id":4})");
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("acknowledged already"));
    EXPECT_EQ(c.request(R"({"cmd":"valve","valve":"V-1","open_percent":0,"id":5})")["ok"], true);
    EXPECT_EQ(c.request(R"({"cmd":"rearm","id":6})")["ok"], true);
    EXPECT_TRUE(wait_state(c, "MONITORING"));
    const json st = status_of(c);
    EXPECT_TRUE(st["alarm"].is_null());
    r = c.request(R"({"cmd":"valve","valve":"V-9","open_percent":10,"id":7})");
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("unknown valve 'V-9'"));
    r = c.request(R"({"cmd":"valve","valve":"V-3","open_percent":10,"id":8})");
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("not driven"));
    r = c.request(R"({"cmd":"valve","valve":"all","open_percent":10,"id":9})");
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("only closing"));
    EXPECT_EQ(c.request(R"({"cmd":"valve","valve":"all","open_percent":0,"id":10})")["ok"], true);
}

TEST(Supervisor, ValveTestsNeedTheConfigsPermission) {
    TempDir dir;
    RunningDaemon d(test::options(dir, quick_config(dir, [](YAML::Node& r) {
                                      r["daemon"]["valve_tests"]["allowed"] = false;
                                  })));
    LineClient c(dir / "leakd.sock");
    (void)c.line();
    const json r = c.request(R"({"cmd":"valve","valve":"V-1","open_percent":100,"id":1})");
    EXPECT_EQ(r["ok"], false);
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("daemon.valve_tests.allowed"));
}

/// In a child that has become uid/gid `id` with the supplementary `groups`, sends `request`
/// and returns the reply line (through a pipe).
/// `request` sent as another user (uid, primary group, supplementary groups); its reply line.
/// The forked child makes system calls only: another thread of this process (the daemon's) may
/// hold the allocator's lock at the fork (ASan's, glibc's), and the child would wait on it for
/// ever. Everything it needs is prepared before the fork.
std::string request_as(const std::string& socket, uid_t id, gid_t gid, std::vector<gid_t> groups,
                       const std::string& request) {
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (socket.size() >= sizeof addr.sun_path) return "socket path too long";
    std::memcpy(addr.sun_path, socket.c_str(), socket.size() + 1);
    const std::string line = request + "\n";
    int p[2];
    if (pipe(p) != 0) return "pipe failed";
    const pid_t pid = fork();
    if (pid == 0) {
        ::close(p[0]);
        const auto say = [&](const char* what) {
            (void)!write(p[1], what, std::strlen(what));
            _exit(0);
        };
        if (setgroups(groups.size(), groups.data()) != 0 || setgid(gid) != 0 || setuid(id) != 0)
            say("drop failed");
        const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
        if (fd < 0 || ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
            say("connect failed");
        if (::send(fd, line.data(), line.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(line.size()))
            say("send failed");
        // The hello line, then the reply: pass on what arrives until two lines are in.
        static char buf[1 << 16];
        std::size_t have = 0;
        int lines = 0;
        while (lines < 2 && have < sizeof buf) {
            pollfd pfd{fd, POLLIN, 0};
            if (::poll(&pfd, 1, 10'000) <= 0) break;
            const ssize_t n = ::recv(fd, buf + have, sizeof buf - have, 0);
            if (n <= 0) break;
            for (ssize_t i = 0; i < n; ++i)
                lines += buf[have + static_cast<std::size_t>(i)] == '\n' ? 1 : 0;
            have += static_cast<std::size_t>(n);
        }
        (void)!write(p[1], buf, have);
        _exit(0);
    }
    ::close(p[1]);
    std::string got;
    char buf[4096];
    ssize_t n;
    while ((n = read(p[0], buf, sizeof buf)) > 0)
        got.append(buf, static_cast<std::size_t>(n));
    ::close(p[0]);
    waitpid(pid, nullptr, 0);
    // The reply: the second line (the first is the hello).
    const auto nl = got.find('\n');
    if (nl == std::string::npos) return got;
    return got.substr(nl + 1);
}

TEST(Supervisor, AValveCommandFromOutsideTheOperatorGroupIsRefused) {
    if (geteuid() != 0) GTEST_SKIP() << "needs root to become another user";
    const group* ng = getgrnam("nogroup");
    ASSERT_NE(ng, nullptr);
    const gid_t operators = ng->gr_gid;
    TempDir dir;
    RunningDaemon d(test::options(dir, quick_config(dir, [](YAML::Node& r) {
                                      r["daemon"]["socket"]["mode"] = "0666";
                                      r["daemon"]["operator_group"] = "nogroup";
                                  })));
    const std::string sock = dir / "leakd.sock";
    // uid 65534 in neither group: refused, for valves and for ack/rearm; status is for anyone.
    std::string r = request_as(sock, 65534, 12345, {},
                               R"({"cmd":"valve","valve":"V-1","open_percent":100,"id":1})");
    EXPECT_THAT(r, HasSubstr("\"ok\":false"));
    EXPECT_THAT(r, HasSubstr("permission denied: uid 65534"));
    r = request_as(sock, 65534, 12345, {}, R"({"cmd":"ack","id":2})");
    EXPECT_THAT(r, HasSubstr("permission denied"));
    r = request_as(sock, 65534, 12345, {}, R"({"cmd":"status","id":3})");
    EXPECT_THAT(r, HasSubstr("\"ok\":true"));
    // In the operator group through a supplementary group: the command gets past the check
    // (then refused by the rules or accepted; either way not for permission).
    r = request_as(sock, 65534, 12345, {operators},
                   R"({"cmd":"valve","valve":"V-1","open_percent":0,"id":4})");
    EXPECT_THAT(r, testing::Not(HasSubstr("permission denied")));
    EXPECT_THAT(r, HasSubstr("\"ok\":true"));
    r = request_as(sock, 65534, operators, {},
                   R"({"cmd":"valve","valve":"V-1","open_percent":0,"id":5})");
    EXPECT_THAT(r, HasSubstr("\"ok\":true"));  // primary group
}

TEST(Supervisor, ABadReloadKeepsTheRunningConfigurationAGoodOneApplies) {
    TempDir dir;
    const std::string cfg =
        quick_config(dir, [](YAML::Node& r) { r["recording"]["enabled"] = true; });
    RunningDaemon d(test::options(dir, cfg));
    LineClient c(dir / "leakd.sock");
    (void)c.line();
    ASSERT_TRUE(wait_state(c, "MONITORING"));
    const std::string good = test::read_file(cfg);
    std::ofstream(cfg) << good << "\ndaemon_typo: 1\n";
    d.reload();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(status_of(c)["valve_tests"]["allowed"], true);  // kept
    const std::string off = test::write_config(
        dir,
        [](YAML::Node& r) {
            r["detector"]["startup_s"] = 5.0;
            r["daemon"]["valve_tests"]["allowed"] = false;
        },
        "config/prototype.yaml", "leakd.yaml");
    d.reload();
    EXPECT_TRUE(
        test::eventually([&] { return status_of(c)["valve_tests"]["allowed"] == false; }, 5));
    const json r = c.request(R"({"cmd":"valve","valve":"V-1","open_percent":100,"id":1})");
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("not allowed"));
    // The recording was reopened: a second file.
    std::size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir / "rec"))
        n += e.is_regular_file();
    EXPECT_GE(n, 2u);
}

TEST(Supervisor, StoppingPutsTheValvesSafeFlushesAndRemovesTheSocket) {
    TempDir dir;
    RunningDaemon d(test::options(
        dir, quick_config(dir, [](YAML::Node& r) { r["recording"]["enabled"] = true; })));
    {
        LineClient c(dir / "leakd.sock");
        (void)c.line();
        ASSERT_TRUE(wait_state(c, "MONITORING"));
        ASSERT_EQ(c.request(R"({"cmd":"valve","valve":"V-1","open_percent":100,"id":1})")["ok"],
                  true);
    }
    EXPECT_EQ(d.stop(), 0);
    EXPECT_FALSE(std::filesystem::exists(dir / "leakd.sock"));
    ASSERT_NE(d.fake, nullptr);
    EXPECT_TRUE(d.fake->deactivated);
    EXPECT_NEAR(d.fake->percent(0), d.fake->safe_percent(0), 1e-9);
    // Every cycle reached the recording.
    std::size_t rows = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir / "rec")) {
        const std::string text = test::read_file(e.path().string());
        rows += static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) - 1;
    }
    EXPECT_EQ(rows, d.fake->reads.load());
}

TEST(Supervisor, AbuseDoesNotStopOthersBeingServedNorMissADeadline) {
    TempDir dir;
    // The real clock at the plant's period, real-time scheduling. Small client buffers, so
    // that a client that does not read loses messages within the test.
    RunningDaemon d(test::options(dir,
                                  quick_config(dir,
                                               [](YAML::Node& r) {
                                                   r["daemon"]["clients"]["queue_messages"] = 16;
                                                   // The storm's connections come and go faster
                                                   // than any limit of 128 would notice: room for
                                                   // them.
                                                   r["daemon"]["clients"]["max_clients"] = 1000;
                                                   r["daemon"]["clients"]["socket_buffer_bytes"] =
                                                       4096;
                                               }),
                                  /*simulated=*/false, 1.0));
    const std::string sock = dir / "leakd.sock";
    LineClient good(sock);
    (void)good.line();
    std::vector<std::unique_ptr<LineClient>> crowd;
    for (int i = 0; i < 100; ++i) {
        crowd.push_back(std::make_unique<LineClient>(sock));
        ASSERT_TRUE(crowd.back()->connected()) << i;
        crowd.back()->send(R"({"cmd":"subscribe","topics":["all"],"id":1})"
                           "\n");
    }
    // One that subscribes to everything and never reads.
    LineClient mute(sock);
    mute.send(R"({"cmd":"subscribe","topics":["all"],"decimation":1,"id":1})"
              "\n");

    // 5 s of abuse (over 40 cycles) while the well-behaved client keeps getting answers,
    // promptly. Returns the deadline misses during that window.
    const auto abuse_window = [&] {
        const auto misses_before = status_of(good)["loop"]["deadline_misses"].get<std::uint64_t>();
        std::atomic<bool> done{false};
        std::thread storm([&] {  // connect/disconnect storm, garbage, 1 MiB lines
            const std::string mib(1 << 20, 'x');
            for (int i = 0; !done; ++i) {
                LineClient s(sock);
                if (i % 3 == 0) s.send("{{{{ garbage ]]\n\x01\x02\x03\n");
                if (i % 50 == 0) s.send(mib + "\n" + mib);
            }
        });
        const auto abuse_end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
        for (int i = 0; std::chrono::steady_clock::now() < abuse_end; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            const json r = good.request(R"({"cmd":"status","id":7})", 5.0);
            EXPECT_TRUE(r.is_object()) << "no reply to status " << i;
            if (!r.is_object()) break;
            EXPECT_EQ(r["ok"], true);
            EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                      2.0);
            std::this_thread::sleep_for(std::chrono::milliseconds(25));
        }
        done = true;
        storm.join();
        return status_of(good)["loop"]["deadline_misses"].get<std::uint64_t>() - misses_before;
    };
    // A miss the abuse causes comes in every window; one that the shared machine causes (a
    // virtual CPU descheduled by its host, a compiler beside the test: wake-up latencies of
    // 100 ms and more are seen then) comes now and then. So: up to three windows, and one of
    // them without a miss.
    std::vector<std::uint64_t> misses;
    for (int w = 0; w < 3 && (misses.empty() || misses.back() != 0); ++w)
        misses.push_back(abuse_window());
    EXPECT_EQ(misses.back(), 0u) << "deadline misses per 5 s window of abuse: "
                                 << testing::PrintToString(misses);

    // A 1 MiB line gets an error reply and the connection stays usable.
    LineClient big(sock);
    (void)big.line();
    big.send(std::string(1 << 20, 'y') + "\n" + R"({"cmd":"status","id":"after"})" + "\n");
    const json err = big.next("reply");
    EXPECT_EQ(err["ok"], false);
    EXPECT_THAT(err["error"].get<std::string>(), HasSubstr("line too long"));
    EXPECT_EQ(big.next("reply")["id"], "after");

    // The crowd was served too.
    for (int i = 0; i < 100; i += 9)
        EXPECT_TRUE(crowd[static_cast<std::size_t>(i)]->next("estimate", 5).is_object()) << i;
    const json st = status_of(good);
    EXPECT_GE(st["clients"]["connected"].get<int>(), 102);
    EXPECT_GT(st["clients"]["messages_dropped"].get<std::uint64_t>(), 0u);  // the mute one's
    EXPECT_EQ(st["loop"]["snapshots_dropped"].get<std::uint64_t>(), 0u);
    // The mute client, reading at last, is told how many it lost.
    EXPECT_TRUE(mute.next("dropped", 10).is_object());
}

TEST(Supervisor, ClientsBeyondTheLimitAreToldAndClosed) {
    TempDir dir;
    RunningDaemon d(test::options(
        dir, quick_config(dir, [](YAML::Node& r) { r["daemon"]["clients"]["max_clients"] = 3; })));
    std::vector<std::unique_ptr<LineClient>> held;
    for (int i = 0; i < 3; ++i) {
        held.push_back(std::make_unique<LineClient>(dir / "leakd.sock"));
        ASSERT_EQ(protocol::parse_message(held.back()->line()).value()["type"], "hello");
    }
    LineClient extra(dir / "leakd.sock");
    const auto m = protocol::parse_message(extra.line());
    ASSERT_TRUE(m);
    EXPECT_EQ((*m)["type"], "refused");
    EXPECT_THAT((*m)["reason"].get<std::string>(), HasSubstr("too many clients"));
    EXPECT_EQ(extra.line(), "<closed>");
    held.pop_back();
    EXPECT_TRUE(test::eventually(
        [&] {
            LineClient again(dir / "leakd.sock");
            const auto h = protocol::parse_message(again.line());
            return h && (*h)["type"] == "hello";
        },
        5));
}

}  // namespace
