// Socket abuse (issue 8 §3), hardware in the loop: the real leakd on SimDaq on the real clock
// (five times faster than the plant, so that events come often; at the plant's own 118 ms
// period where deadlines are counted), abused through its socket as a hostile or broken client
// would: bytes that are not UTF-8, lines split across many writes, half-closed connections, a
// thousand connect/disconnect cycles, JSON nested beyond the parser's limit, over-long lines, a
// client that never reads, binary garbage. Each abuse is answered as docs/protocol.md says; and
// under all of them at once a well-behaved watcher gets every event, the daemon's memory and
// descriptors stay bounded and the loop misses no deadline. The last test prints the RSS figures of
// docs/reliability.md §3.

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <poll.h>
#include <pthread.h>
#include <random>
#include <sched.h>
#include <signal.h>
#include <sstream>
#include <string>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <thread>
#include <time.h>
#include <unistd.h>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "unix_connect.hpp"

using json = nlohmann::json;
using testing::HasSubstr;

namespace {

const std::string src = LEAKD_SOURCE_DIR;
using Clock = std::chrono::steady_clock;

void sleep_ms(int ms) {
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

bool eventually(const std::function<bool()>& ok, double timeout_s) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < end) {
        if (ok()) return true;
        sleep_ms(20);
    }
    return ok();
}

struct TempDir {
    std::filesystem::path path;
    TempDir() {
        std::string t = (std::filesystem::temp_directory_path() / "leakd-abuse-XXXXXX").string();
        path = ::mkdtemp(t.data());
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    [[nodiscard]] std::string operator/(const std::string& n) const { return (path / n).string(); }
};

std::string read_file(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// A `/proc/<pid>/status` field in kB (VmRSS, VmHWM), -1 when absent.
long proc_status_kb(pid_t pid, const std::string& field) {
    std::istringstream in(read_file("/proc/" + std::to_string(pid) + "/status"));
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(field + ":", 0) == 0) return std::stol(line.substr(field.size() + 1));
    return -1;
}

long open_fds(pid_t pid) {
    std::error_code ec;
    long n = 0;
    for (auto it = std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec);
         !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
        ++n;
    return n;
}

/// The simulated prototype with small client queues (16 messages, 4 KiB of kernel buffer): a
/// client that does not read loses events within seconds instead of minutes. And
/// room for a thousand clients: connections closed at once are queued faster than leakd sees
/// them close, which the default limit of 128 would refuse.
std::string write_config(const TempDir& dir) {
    std::string text = read_file(src + "/config/prototype-sim.yaml");
    const std::string anchor = "\n  valve_tests:";
    const auto at = text.find(anchor);
    if (at == std::string::npos) return {};
    text.insert(at,
                "\n  clients: {queue_messages: 16, socket_buffer_bytes: 4096, max_clients: 2000}");
    std::ofstream(dir / "leakd.yaml") << text;
    return dir / "leakd.yaml";
}

/// leakd in a child process on the leak-free day on the real clock, `time_scale` times faster
/// than the plant; its stderr in a log file.
class Leakd {
  public:
    Leakd(const TempDir& dir, double time_scale) {
        socket = dir / "leakd.sock";
        log = dir / "leakd.log";
        const std::string cfg = write_config(dir);
        if (cfg.empty()) return;
        pid_ = ::fork();
        if (pid_ == 0) {
            (void)std::freopen(log.c_str(), "w", stderr);
            const std::string sc = src + "/config/scenarios/leak-free-day.yaml";
            const std::string rec = dir / "rec";
            const std::string scale = std::to_string(time_scale);
            ::execl(LEAKD_BIN, LEAKD_BIN, "--config", cfg.c_str(), "--scenario", sc.c_str(),
                    "--socket", socket.c_str(), "--record-dir", rec.c_str(), "--time-scale",
                    scale.c_str(), static_cast<char*>(nullptr));
            std::_Exit(127);
        }
        for (int i = 0; i < 400 && !std::filesystem::exists(socket); ++i)
            sleep_ms(25);
    }
    ~Leakd() {
        if (pid_ > 0) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
    }
    Leakd(const Leakd&) = delete;
    Leakd& operator=(const Leakd&) = delete;

    [[nodiscard]] bool alive() const { return pid_ > 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0; }
    [[nodiscard]] long rss_kb() const { return proc_status_kb(pid_, "VmRSS"); }
    [[nodiscard]] long fds() const { return open_fds(pid_); }
    /// SIGTERM and the exit code (-1 if it did not exit within 20 s).
    int terminate() {
        ::kill(pid_, SIGTERM);
        const auto end = Clock::now() + std::chrono::seconds(20);
        while (Clock::now() < end) {
            int st = 0;
            if (::waitpid(pid_, &st, WNOHANG) == pid_) {
                pid_ = -1;
                return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
            }
            sleep_ms(20);
        }
        return -1;
    }
    std::string socket, log;

  private:
    pid_t pid_ = -1;
};

/// One connection, blocking writes, lines read with a timeout.
class Client {
  public:
    explicit Client(const std::string& path) { fd_ = leakd::hil::connect_unix(path); }
    ~Client() {
        if (fd_ >= 0) ::close(fd_);
    }
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;

    [[nodiscard]] bool connected() const { return fd_ >= 0; }
    [[nodiscard]] bool closed() const { return closed_; }
    [[nodiscard]] int fd() const { return fd_; }

    /// Every byte, blocking; false when the daemon has gone.
    bool send(std::string_view bytes) {
        while (!bytes.empty()) {
            const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) return false;
            bytes.remove_prefix(static_cast<std::size_t>(n));
        }
        return true;
    }
    void shut_wr() { ::shutdown(fd_, SHUT_WR); }
    /// What the socket takes within the timeout, never blocking longer: the bytes sent.
    std::size_t send_for(std::string_view bytes, double timeout_s) {
        const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
        std::size_t sent = 0;
        while (sent < bytes.size() && Clock::now() < end) {
            pollfd p{fd_, POLLOUT, 0};
            if (::poll(&p, 1, 10) <= 0) continue;
            const ssize_t n =
                ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
            if (n > 0) sent += static_cast<std::size_t>(n);
            if (n < 0 && errno != EAGAIN && errno != EINTR) break;
        }
        return sent;
    }

    /// The next line (without its newline); nullopt on timeout or at the end of the stream.
    std::optional<std::string> line(double timeout_s = 10.0) {
        const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
        for (;;) {
            if (const auto nl = buf_.find('\n'); nl != std::string::npos) {
                std::string l = buf_.substr(0, nl);
                buf_.erase(0, nl + 1);
                return l;
            }
            if (closed_) return std::nullopt;
            const auto left =
                std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count();
            if (left < 0) return std::nullopt;
            pollfd p{fd_, POLLIN, 0};
            if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
            char b[65536];
            const ssize_t n = ::recv(fd_, b, sizeof b, 0);
            if (n <= 0) {
                closed_ = true;
                continue;
            }
            buf_.append(b, static_cast<std::size_t>(n));
        }
    }
    /// The next message (a line that is not a JSON object is a failure), null on timeout.
    json message(double timeout_s = 10.0) {
        for (;;) {
            const auto l = line(timeout_s);
            if (!l) return nullptr;
            json m = json::parse(*l, nullptr, false);  // strict: rejects invalid UTF-8 too
            if (m.is_object()) return m;
            ADD_FAILURE() << "leakd sent a line that is not a JSON object: " << l->substr(0, 200);
        }
    }
    /// The next message of a type, others skipped; null on timeout.
    json next(std::string_view type, double timeout_s = 10.0) {
        for (;;) {
            json m = message(timeout_s);
            if (m.is_null() || m["type"] == type) return m;
        }
    }
    /// Sends a request and returns its reply (found by its id), null on timeout.
    json request(const json& req, double timeout_s = 10.0) {
        if (!send(req.dump() + "\n")) return nullptr;
        for (;;) {
            json m = next("reply", timeout_s);
            if (m.is_null() || m["id"] == req["id"]) return m;
        }
    }
    /// Everything until the end of the stream; false when it did not end within the timeout.
    bool read_to_end(std::vector<json>& out, double timeout_s) {
        const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
        while (Clock::now() < end) {
            json m = message(std::chrono::duration<double>(end - Clock::now()).count());
            if (!m.is_null()) out.push_back(m);
            if (closed_ && buf_.find('\n') == std::string::npos) return true;
        }
        return false;
    }

  private:
    int fd_ = -1;
    bool closed_ = false;
    std::string buf_;
};

json status_of(Client& c) {
    static int n = 0;
    const json r = c.request({{"cmd", "status"}, {"id", "status-" + std::to_string(++n)}});
    return r.is_object() ? r["result"] : json();
}

/// A well-behaved client: subscribed to every topic at full rate and read, in its own thread,
/// as fast as leakd writes. It must get every message: seq 1, 2, 3, ... with no gap, an
/// estimate for every sample (k, k + 1, ...), never a `dropped` notice.
class Watcher {
  public:
    explicit Watcher(const std::string& sock) : c_(sock) {
        ok_ = c_.connected() &&
              c_.request({{"cmd", "subscribe"}, {"topics", {"all"}}, {"decimation", 1}, {"id", 1}})
                  .value("ok", false);
        seq_ = 2;  // hello, reply
        thread_ = std::thread([this] { run(); });
    }
    ~Watcher() { stop(); }
    Watcher(const Watcher&) = delete;
    Watcher& operator=(const Watcher&) = delete;
    void stop() {
        done_ = true;
        if (thread_.joinable()) thread_.join();
    }
    [[nodiscard]] bool subscribed() const { return ok_; }
    [[nodiscard]] std::uint64_t estimates() const { return estimates_; }

    // After stop():
    std::uint64_t messages = 0, seq_gaps = 0, k_gaps = 0, dropped = 0, alarms = 0, first_k = 0,
                  last_k = 0;
    bool closed = false;

  private:
    void run() {
        while (!done_) {
            const json m = c_.message(0.1);
            if (m.is_null()) {
                if (c_.closed()) {
                    closed = true;
                    return;
                }
                continue;
            }
            ++messages;
            const auto seq = m.value("seq", std::uint64_t{0});
            if (seq != seq_ + 1) ++seq_gaps;
            seq_ = seq;
            const std::string type = m.value("type", "");
            if (type == "dropped") ++dropped;
            if (type == "alarm") ++alarms;
            if (type == "estimate") {
                const auto k = m.value("k", std::uint64_t{0});
                if (estimates_ > 0 && k != last_k + 1) ++k_gaps;
                if (estimates_ == 0) first_k = k;
                last_k = k;
                ++estimates_;
            }
        }
    }
    Client c_;
    bool ok_ = false;
    std::uint64_t seq_ = 0;
    std::atomic<std::uint64_t> estimates_{0};
    std::atomic<bool> done_{false};
    std::thread thread_;
};

/// How late this machine itself wakes a thread at leakd's real-time priority (80, SCHED_FIFO
/// when allowed), one probe pinned to each CPU, 1 ms period: a shared VM stalls whole CPUs
/// now and then (tens of ms), and a deadline leakd misses then is the machine's, not the
/// abuse's. A miss while no probe saw a stall is leakd's own.
class StallProbe {
  public:
    StallProbe() {
        const int cpus = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
        worst_ns_ = std::vector<std::atomic<std::int64_t>>(static_cast<std::size_t>(cpus));
        for (int cpu = 0; cpu < cpus; ++cpu)
            threads_.emplace_back([this, cpu] { run(cpu); });
    }
    ~StallProbe() { stop(); }
    StallProbe(const StallProbe&) = delete;
    StallProbe& operator=(const StallProbe&) = delete;
    void stop() {
        done_ = true;
        for (auto& t : threads_)
            if (t.joinable()) t.join();
    }
    /// The latest wake-up seen on any CPU, ms.
    [[nodiscard]] double worst_ms() const {
        std::int64_t w = 0;
        for (const auto& v : worst_ns_)
            w = std::max(w, v.load());
        return static_cast<double>(w) / 1e6;
    }

  private:
    static std::int64_t now_ns() {
        timespec t{};
        clock_gettime(CLOCK_MONOTONIC, &t);
        return std::int64_t{t.tv_sec} * 1'000'000'000 + t.tv_nsec;
    }
    void run(int cpu) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(cpu, &set);
        (void)pthread_setaffinity_np(pthread_self(), sizeof set, &set);
        sched_param p{};
        p.sched_priority = 80;
        (void)pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);  // best effort
        auto& worst = worst_ns_[static_cast<std::size_t>(cpu)];
        std::int64_t next = now_ns();
        while (!done_) {
            next += 1'000'000;
            timespec ts{};
            ts.tv_sec = static_cast<time_t>(next / 1'000'000'000);
            ts.tv_nsec = static_cast<long>(next % 1'000'000'000);
            clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
            const std::int64_t now = now_ns(), late = now - next;
            if (late > worst.load()) worst = late;
            if (late > 1'000'000) next = now;  // after a stall, from now on
        }
    }
    std::vector<std::atomic<std::int64_t>> worst_ns_;
    std::vector<std::thread> threads_;
    std::atomic<bool> done_{false};
};

// ---- the abuses: each sends its cases, checks the answers, and returns how many cases ------

const json after_id = "after";

const std::string after_line = R"({"cmd":"status","id":"after"})"
                               "\n";

/// The connection still answers, in order, after what was sent: the reply to a status
/// request sent last (here, or by the caller) comes, and the replies before it are returned.
std::vector<json> replies_until_after(Client& c, bool send_it = true) {
    std::vector<json> before;
    if (send_it) c.send(after_line);
    for (;;) {
        const json m = c.next("reply", 20.0);
        if (m.is_null()) {
            ADD_FAILURE() << "no reply to the status request sent after the abuse";
            return before;
        }
        if (m["id"] == after_id) {
            EXPECT_EQ(m["ok"], true);
            return before;
        }
        before.push_back(m);
    }
}

/// Lines that are not UTF-8 (or whose escapes are not Unicode): each gets one error reply,
/// itself valid JSON in valid UTF-8, and valid UTF-8 beyond ASCII is echoed byte for byte.
int non_utf8(const std::string& sock) {
    using namespace std::string_literals;
    const std::vector<std::string> bad = {
        "\xff\xfe\xfd",                                               // bytes never in UTF-8
        "\x80\x81\x82",                                               // continuation bytes alone
        R"({"cmd":"status","id":")"s + "\xc3\x28" + R"("})",          // a bad continuation
        R"({"cmd":"status","id":")"s + "\xc0\xaf" + R"("})",          // an overlong '/'
        R"({"cmd":"status","id":")"s + "\xed\xa0\x80" + R"("})",      // a surrogate, encoded
        R"({"cmd":"status","id":")"s + "\xf4\x90\x80\x80" + R"("})",  // beyond U+10FFFF
        R"({"cmd":"status","id":")"s + "\xf8\x88\x80\x80\x80" + R"("})",  // a 5-byte form
        R"({"cmd":"status","id":")"s + "\xe2\x82" + R"("})",              // a sequence cut short
        R"({"cmd":"status","id":"caf)"s + "\xe9" + R"("})",               // Latin-1
        R"({"cmd":")"s + "\xfe\xff" + R"("})",                            // in the command name
        R"({"cmd":"status",")"s + "\xff" + R"(":1})",                     // in a key
        "{\"cmd\":\"sta\0tus\"}"s,                                        // a NUL byte
        R"({"cmd":"status","id":"\ud800"})",                              // a lone surrogate escape
    };
    Client c(sock);
    EXPECT_EQ(c.next("hello")["type"], "hello");
    std::string all;
    for (const auto& b : bad)
        all += b + "\n";
    c.send(all);
    const auto replies = replies_until_after(c);
    EXPECT_EQ(replies.size(), bad.size()) << "one reply per line";
    for (const auto& r : replies) {
        EXPECT_EQ(r["ok"], false) << r.dump();
        EXPECT_TRUE(r["id"].is_null()) << r.dump();
        EXPECT_THAT(r.value("error", ""), HasSubstr("not JSON")) << r.dump();
    }
    // Valid UTF-8 beyond ASCII is a string like any other.
    const std::string id =
        "d\xc3\xa9"
        "bit \xe2\x9c\x93 \xe6\xb0\xb4 \xf0\x9f\x98\x80";
    const json r = c.request({{"cmd", "status"}, {"id", id}});
    EXPECT_EQ(r["ok"], true);
    EXPECT_EQ(r["id"], id);
    return static_cast<int>(bad.size()) + 1;
}

/// Lines cut into many writes, at every place: one byte at a time, the CR of a CR-LF apart
/// from its LF, several lines in one write, a 60 000-byte line in 60 writes, 200 lines cut at
/// random. Every line is one request, answered in order.
int split_lines(const std::string& sock) {
    Client c(sock);
    EXPECT_EQ(c.next("hello")["type"], "hello");
    int cases = 0;
    auto expect_reply = [&](const json& id) {
        const json r = c.next("reply");
        EXPECT_EQ(r["id"], id) << r.dump().substr(0, 300);
        EXPECT_EQ(r["ok"], true) << r.dump().substr(0, 300);
        ++cases;
        return r;
    };
    // One byte per write, 1 ms apart: leakd reads them one by one.
    for (char ch : std::string(R"({"cmd":"status","id":"bytewise"})"
                               "\n")) {
        c.send(std::string_view(&ch, 1));
        sleep_ms(1);
    }
    expect_reply("bytewise");
    c.send(R"({"cmd":"status","id":"crlf"})"
           "\r");
    sleep_ms(20);
    c.send("\n");
    expect_reply("crlf");
    c.send(R"({"cmd":"status","id":"a"})"
           "\n"
           R"({"cmd":"status","id":"b"})"
           "\n"
           R"({"cmd":"sta)");
    sleep_ms(20);
    c.send(R"(tus","id":"c"})"
           "\n");
    for (const char* id : {"a", "b", "c"})
        expect_reply(id);
    // Within the 64 KiB limit: accepted, the id echoed whole.
    const std::string long_id(60000, 'i');
    const std::string long_line = json{{"cmd", "status"}, {"id", long_id}}.dump() + "\n";
    for (std::size_t at = 0; at < long_line.size(); at += 1000) {
        c.send(std::string_view(long_line).substr(at, 1000));
        if (at % 10000 == 0) sleep_ms(1);
    }
    expect_reply(long_id);
    // 200 requests cut at random (a fixed seed) into writes of 1 to 64 bytes; read in batches
    // of 50: leakd stops reading a client that leaves more than its queue and 64 replies
    // unread (80 here).
    std::mt19937 rng(8);
    for (int batch = 0; batch < 4; ++batch) {
        std::string stream;
        for (int i = 50 * batch; i < 50 * (batch + 1); ++i)
            stream += json{{"cmd", "unsubscribe"}, {"topics", {"log"}}, {"id", i}}.dump() + "\n";
        for (std::size_t at = 0; at < stream.size();) {
            const std::size_t n = std::uniform_int_distribution<std::size_t>(1, 64)(rng);
            c.send(std::string_view(stream).substr(at, n));
            at += n;
            if (rng() % 8 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        for (int i = 50 * batch; i < 50 * (batch + 1); ++i)
            expect_reply(i);
    }
    return cases;
}

/// A client that closes its sending end (shutdown(SHUT_WR), as `socat` does at the end of its
/// input) after its requests: it gets every reply, those that wait a cycle for the real-time
/// loop too, and then the connection is closed.
int half_closed(const std::string& sock) {
    struct Case {
        const char* what;
        std::string send;
        std::vector<json> ids;  ///< the replies expected, in order
    };
    std::string hundred;
    std::vector<json> hundred_ids;
    for (int i = 0; i < 100; ++i) {
        hundred += json{{"cmd", "unsubscribe"}, {"topics", {"log"}}, {"id", i}}.dump() + "\n";
        hundred_ids.emplace_back(i);
    }
    const std::vector<Case> cases = {
        {"status",
         R"({"cmd":"status","id":"s"})"
         "\n",
         {"s"}},
        {"a valve closed (applied by the loop)",
         R"({"cmd":"valve","valve":"V-1","open_percent":0,"id":"v"})"
         "\n",
         {"v"}},
        {"rearm without an alarm (refused by the loop)",
         R"({"cmd":"rearm","id":"r"})"
         "\n",
         {"r"}},
        {"ack without an alarm (refused by the loop)",
         R"({"cmd":"ack","id":"k"})"
         "\n",
         {"k"}},
        {"subscribed to every event at full rate, then status",
         R"({"cmd":"subscribe","topics":["all"],"decimation":1,"id":"sub"})"
         "\n"
         R"({"cmd":"status","id":"s2"})"
         "\n",
         {"sub", "s2"}},
        {"100 requests", hundred, hundred_ids},
        {"nothing sent", "", {}},
        {"half a line (not a request: no newline)", R"({"cmd":"sta)", {}},
    };
    for (const auto& k : cases) {
        Client c(sock);
        c.send(k.send);
        c.shut_wr();
        std::vector<json> got;
        EXPECT_TRUE(c.read_to_end(got, 10.0)) << k.what << ": not closed after its replies";
        if (got.empty()) {
            ADD_FAILURE() << k.what << ": nothing received, not even the hello";
            continue;
        }
        EXPECT_EQ(got.front()["type"], "hello") << k.what;
        std::vector<json> ids;
        for (const auto& m : got)
            if (m["type"] == "reply") ids.push_back(m["id"]);
        EXPECT_EQ(ids, k.ids) << k.what;
        for (const auto& m : got)
            if (m["type"] == "reply" && m["id"] == "v" && geteuid() == 0) {
                // As root the command passes the operator check and the loop applies it.
                EXPECT_EQ(m["ok"], true) << m.dump();
                EXPECT_TRUE(m["result"]["applied_t_s"].is_number()) << m.dump();
            }
    }
    return static_cast<int>(cases.size());
}

/// Connect and disconnect, four ways: closed at once, after the hello, after a request whose
/// reply is never read, in the middle of a line.
int connect_cycles(const std::string& sock, int n) {
    int failed = 0;
    for (int i = 0; i < n; ++i) {
        Client s(sock);
        if (!s.connected()) {
            ++failed;
            continue;
        }
        switch (i % 4) {
            case 0:
                break;
            case 1:
                if (s.next("hello", 10.0).is_null()) ++failed;
                break;
            case 2:
                s.send(R"({"cmd":"status","id":1})"
                       "\n");
                break;
            default:
                s.send(R"({"cmd":"subscribe","top)");
                break;
        }
    }
    EXPECT_EQ(failed, 0) << "connections refused or never greeted";
    return n;
}

std::string nested_arrays(std::size_t levels) {
    return std::string(levels, '[') + std::string(levels, ']');
}

/// JSON nested around and beyond the parser's limit of 64 levels (protocol::max_request_depth):
/// 64 is accepted and echoed, deeper is refused without parsing further, deeper than a line
/// holds is too long; the connection stays usable.
int nesting(const std::string& sock) {
    Client c(sock);
    EXPECT_EQ(c.next("hello")["type"], "hello");
    auto id_line = [](const std::string& id) { return R"({"cmd":"status","id":)" + id + "}\n"; };
    std::string objects = "{}";
    for (int i = 0; i < 64; ++i)
        objects = R"({"a":)" + objects + "}";
    const std::string too_deep = "nested deeper than 64 levels";
    struct Case {
        std::string line;
        std::string error;  ///< empty: accepted
    };
    const std::vector<Case> cases = {
        {id_line(nested_arrays(63)), ""},                   // 64 levels with the request
        {id_line(nested_arrays(64)), too_deep},             // 65
        {id_line(objects), too_deep},                       // objects, 66
        {nested_arrays(65) + "\n", too_deep},               // at the top
        {id_line(nested_arrays(32000)), too_deep},          // a 64 KiB line
        {std::string(65000, '[') + "\n", too_deep},         // never closed
        {std::string(65000, '{') + "\n", "not JSON"},       // not even an object's key
        {id_line(nested_arrays(100000)), "line too long"},  // 200 KB
    };
    for (const auto& k : cases) {
        c.send(k.line);
        const json r = c.next("reply", 20.0);
        if (!r.is_object()) {
            ADD_FAILURE() << "no reply to " << k.line.substr(0, 80);
            return 0;
        }
        if (k.error.empty()) {
            EXPECT_EQ(r["ok"], true) << r.dump().substr(0, 200);
            json id = r["id"];
            int levels = 0;
            while (id.is_array()) {
                ++levels;
                if (id.empty()) break;
                json inner = id[0];
                id = std::move(inner);
            }
            EXPECT_EQ(levels, 63) << "the id echoed whole";
        } else {
            EXPECT_EQ(r["ok"], false) << r.dump().substr(0, 200);
            EXPECT_THAT(r.value("error", ""), HasSubstr(k.error)) << k.line.substr(0, 80);
        }
    }
    EXPECT_TRUE(replies_until_after(c).empty());
    return static_cast<int>(cases.size());
}

/// Lines beyond the 64 KiB limit: one error reply each (`id` null), in the order of the
/// requests, the line skipped to its newline, the connection kept.
int overlong_lines(const std::string& sock) {
    constexpr std::size_t limit = 65536;
    Client c(sock);
    EXPECT_EQ(c.next("hello")["type"], "hello");
    auto padded = [](std::size_t size, const char* id) {  // a status request of exactly `size`
        std::string l = std::string(R"({"cmd":"status","id":")") + id + "\"";
        l += std::string(size - l.size() - 1, ' ') + "}";
        return l;
    };
    int cases = 0;
    // At the limit: a request; one byte beyond: too long.
    c.send(padded(limit, "at-limit") + "\n" + padded(limit + 1, "beyond") + "\n");
    json r = c.next("reply");
    EXPECT_EQ(r["id"], "at-limit");
    EXPECT_EQ(r["ok"], true);
    r = c.next("reply");
    EXPECT_TRUE(r["id"].is_null());
    EXPECT_THAT(r.value("error", ""), HasSubstr("line too long"));
    cases += 2;
    // Requests and over-long lines mixed in one write: the replies keep the order.
    const std::string mib(1 << 20, 'x');
    c.send(R"({"cmd":"status","id":1})"
           "\n" +
           mib + "\n" + R"({"cmd":"status","id":2})" + "\n" + mib + "\n");
    std::vector<json> got;
    for (int i = 0; i < 4; ++i)
        got.push_back(c.next("reply")["id"]);
    EXPECT_EQ(got, (std::vector<json>{1, nullptr, 2, nullptr}));
    cases += 2;
    // 16 MiB without a newline in 64 KiB writes, then its newline: one reply.
    const std::string chunk(65536, 'z');
    for (int i = 0; i < 256; ++i)
        c.send(chunk);
    c.send("\n");
    const auto replies = replies_until_after(c);
    EXPECT_EQ(replies.size(), 1u);
    for (const auto& m : replies)
        EXPECT_THAT(m.value("error", ""), HasSubstr("line too long"));
    ++cases;
    return cases;
}

/// Binary garbage, newlines at random among it: every line answered, the connection kept.
/// And a client that sends garbage and never reads its replies: leakd stops reading it (its
/// replies are bounded), the others do not notice.
int garbage(const std::string& sock, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::string bytes(1 << 20, '\0');
    for (auto& b : bytes)
        b = static_cast<char>(rng() & 0xff);
    bytes += '\n';
    std::size_t lines = 0;  // what leakd answers: the lines not empty once a CR is dropped
    for (std::size_t at = 0, nl; (nl = bytes.find('\n', at)) != std::string::npos; at = nl + 1)
        lines += nl > at && !(nl == at + 1 && bytes[at] == '\r');
    {
        Client mute(sock);
        const std::size_t sent = mute.send_for(bytes, 1.0);
        EXPECT_LT(sent, bytes.size()) << "leakd reads on from a client that reads no reply";
    }
    Client c(sock);
    EXPECT_EQ(c.next("hello")["type"], "hello");
    // Written from another thread: this one reads the replies meanwhile.
    std::thread writer([&] { c.send(bytes + after_line); });
    const auto replies = replies_until_after(c, false);
    writer.join();
    EXPECT_EQ(replies.size(), lines) << "one reply per line";
    for (const auto& m : replies)
        EXPECT_EQ(m["ok"], false) << m.dump().substr(0, 200);
    return 2;
}

// ---- the tests -----------------------------------------------------------------------------

class SocketAbuse : public testing::Test {
  protected:
    void SetUp() override {
        d_ = std::make_unique<Leakd>(dir_, time_scale());
        ASSERT_TRUE(std::filesystem::exists(d_->socket)) << read_file(d_->log);
        ctl_ = std::make_unique<Client>(d_->socket);
        ASSERT_TRUE(ctl_->next("hello").is_object());
        // The loop is running: the first cycle's time is there.
        ASSERT_TRUE(eventually([&] { return status_of(*ctl_)["t_s"].is_number(); }, 10.0));
    }
    void TearDown() override {
        if (d_ && d_->alive()) {
            EXPECT_EQ(d_->terminate(), 0) << read_file(d_->log).substr(0, 4000);
        } else if (d_) {
            ADD_FAILURE() << "leakd died: " << read_file(d_->log).substr(0, 4000);
        }
    }
    /// The real clock, this many times faster than the plant.
    [[nodiscard]] virtual double time_scale() const { return 5.0; }
    [[nodiscard]] const std::string& sock() const { return d_->socket; }
    /// Connected clients, leakd's view (this test's control client included).
    int connected() { return status_of(*ctl_)["clients"]["connected"].get<int>(); }

    TempDir dir_;
    std::unique_ptr<Leakd> d_;
    std::unique_ptr<Client> ctl_;
};

TEST_F(SocketAbuse, BytesThatAreNotUtf8AreAnsweredOneReplyPerLine) {
    EXPECT_EQ(non_utf8(sock()), 14);
    EXPECT_TRUE(d_->alive());
}

TEST_F(SocketAbuse, LinesSplitAcrossManyWritesAreReassembled) {
    EXPECT_EQ(split_lines(sock()), 206);
}

TEST_F(SocketAbuse, HalfClosedConnectionsGetTheirRepliesThenAreClosed) {
    EXPECT_EQ(half_closed(sock()), 8);
    EXPECT_TRUE(eventually([&] { return connected() == 1; }, 5.0)) << connected();
}

TEST_F(SocketAbuse, AThousandConnectDisconnectCyclesLeaveNothingBehind) {
    const json before = status_of(*ctl_)["clients"];
    const long fds = d_->fds();
    EXPECT_EQ(connect_cycles(sock(), 1000), 1000);
    EXPECT_TRUE(eventually([&] { return connected() == 1; }, 10.0)) << connected();
    EXPECT_TRUE(eventually([&] { return d_->fds() == fds; }, 10.0))
        << d_->fds() << " descriptors open, " << fds << " before";
    const json after = status_of(*ctl_)["clients"];
    EXPECT_EQ(after["served"].get<int>() - before["served"].get<int>(), 1000);
}

TEST_F(SocketAbuse, NestingBeyondSixtyFourLevelsIsRefusedAndTheConnectionStaysUsable) {
    EXPECT_EQ(nesting(sock()), 8);
}

TEST_F(SocketAbuse, OverlongLinesAreAnsweredOnceInOrderAndSkipped) {
    EXPECT_EQ(overlong_lines(sock()), 5);
}

TEST_F(SocketAbuse, GarbageIsAnsweredAndAClientThatNeverReadsItsRepliesIsBounded) {
    EXPECT_EQ(garbage(sock(), 1), 2);
}

TEST_F(SocketAbuse, ASlowClientLosesOnlyItsOwnEventsAndIsToldHowMany) {
    Watcher watcher(sock());
    ASSERT_TRUE(watcher.subscribed());
    Client slow(sock());
    ASSERT_TRUE(
        slow.request(
                {{"cmd", "subscribe"}, {"topics", {"estimate"}}, {"decimation", 1}, {"id", "slow"}})
            .value("ok", false));
    // It does not read: its 64 messages and 8 KiB fill within two seconds.
    ASSERT_TRUE(eventually(
        [&] { return status_of(*ctl_)["clients"]["messages_dropped"].get<std::uint64_t>() > 50; },
        30.0));
    // It reads at last, and keeps up for a second.
    std::uint64_t estimates = 0, dropped = 0, total = 0, first_k = 0, last_k = 0, seq_gaps = 0;
    std::uint64_t seq = 2;  // hello, reply
    const auto until = Clock::now() + std::chrono::seconds(2);
    while (Clock::now() < until) {
        const json m = slow.message(1.0);
        ASSERT_TRUE(m.is_object());
        if (m["seq"].get<std::uint64_t>() != seq + 1) ++seq_gaps;
        seq = m["seq"].get<std::uint64_t>();
        if (m["type"] == "dropped") {
            dropped += m["count"].get<std::uint64_t>();
            total = m["total"].get<std::uint64_t>();
        } else if (m["type"] == "estimate") {
            if (estimates++ == 0) first_k = m["k"].get<std::uint64_t>();
            last_k = m["k"].get<std::uint64_t>();
        }
    }
    watcher.stop();
    EXPECT_GT(dropped, 50u);
    EXPECT_EQ(total, dropped);
    EXPECT_EQ(seq_gaps, 0u) << "what is queued is delivered; only events are dropped";
    // Every sample from the first estimate it got to the last: received or counted as lost.
    EXPECT_EQ(last_k - first_k + 1, estimates + dropped);
    // leakd's count is this client's alone: the watcher lost nothing.
    EXPECT_EQ(status_of(*ctl_)["clients"]["messages_dropped"].get<std::uint64_t>(), total);
    EXPECT_GT(watcher.estimates(), 50u);
    EXPECT_EQ(watcher.dropped, 0u);
    EXPECT_EQ(watcher.seq_gaps, 0u);
    EXPECT_EQ(watcher.k_gaps, 0u);
}

/// At the plant's own period (118 ms, as on the rig): on this shared VM a 23.6 ms period
/// (x5) is missed now and then with no abuse at all (wake-ups 20 to 120 ms late), which would
/// hide what the abuse does.
class SocketAbuseAtThePlantsPeriod : public SocketAbuse {
  protected:
    [[nodiscard]] double time_scale() const override { return 1.0; }
};

/// Every abuse above, four rounds, while a watcher reads every event and a slow client reads
/// none: the watcher misses nothing, no alarm, no deadline missed, no snapshot lost, every
/// descriptor given back, and the RSS bounded (it may grow in the first round as the
/// allocator's pools fill, but the rounds after it must not grow it again).
TEST_F(SocketAbuseAtThePlantsPeriod,
       UnderEveryAbuseAWatcherMissesNoEventMemoryStaysBoundedNoDeadlineIsMissed) {
    Watcher watcher(sock());
    ASSERT_TRUE(watcher.subscribed());
    Client slow(sock());
    ASSERT_TRUE(
        slow.request({{"cmd", "subscribe"}, {"topics", {"all"}}, {"decimation", 1}, {"id", "slow"}})
            .value("ok", false));
    // Until the slow client's queue is full: it is dropping already.
    ASSERT_TRUE(eventually(
        [&] { return status_of(*ctl_)["clients"]["messages_dropped"].get<std::uint64_t>() > 0; },
        20.0));
    StallProbe probe;
    const json loop0 = status_of(*ctl_)["loop"];
    const long rss0 = d_->rss_kb(), fds0 = d_->fds();
    const auto t0 = Clock::now();

    constexpr int rounds = 4;  // some 30 cycles each
    int cases = 0;
    std::vector<long> rss;
    for (int round = 0; round < rounds; ++round) {
        std::string took;
        auto timed = [&](const char* what, const std::function<int()>& abuse) {
            const auto start = Clock::now();
            const int n = abuse();
            char b[96];
            std::snprintf(b, sizeof b, " %s %d in %.2f s;", what, n,
                          std::chrono::duration<double>(Clock::now() - start).count());
            took += b;
            return n;
        };
        const auto s = sock();
        cases = timed("non-UTF-8", [&] { return non_utf8(s); }) +
                timed("split", [&] { return split_lines(s); }) +
                timed("half-closed", [&] { return half_closed(s); }) +
                timed("connect/disconnect", [&] { return connect_cycles(s, 1000); }) +
                timed("nesting", [&] { return nesting(s); }) +
                timed("over-long", [&] { return overlong_lines(s); }) +
                timed("garbage", [&] { return garbage(s, static_cast<std::uint32_t>(round + 1)); });
        // What leakd still owes the abusers goes out (or they are gone) before measuring.
        ASSERT_TRUE(eventually([&] { return connected() == 3; }, 10.0)) << connected();
        rss.push_back(d_->rss_kb());
        std::printf("round %d:%s RSS %ld kB\n", round + 1, took.c_str(), rss.back());
    }
    const double abuse_s = std::chrono::duration<double>(Clock::now() - t0).count();
    const json st = status_of(*ctl_);
    const json& loop1 = st["loop"];
    probe.stop();
    sleep_ms(500);  // the last events reach the watcher
    watcher.stop();

    std::printf(
        "abuse: %d cases per round, %d rounds in %.1f s; watcher: %llu messages, %llu "
        "estimates (k %llu to %llu), %llu gaps; slow client: %llu events dropped\n",
        cases, rounds, abuse_s, static_cast<unsigned long long>(watcher.messages),
        static_cast<unsigned long long>(watcher.estimates()),
        static_cast<unsigned long long>(watcher.first_k),
        static_cast<unsigned long long>(watcher.last_k),
        static_cast<unsigned long long>(watcher.k_gaps + watcher.seq_gaps),
        static_cast<unsigned long long>(st["clients"]["messages_dropped"].get<std::uint64_t>()));
    std::printf(
        "RSS before %ld kB after round 1 %ld kB after round %d %ld kB; descriptors %ld "
        "before, %ld after\n",
        rss0, rss.front(), rounds, rss.back(), fds0, d_->fds());
    std::printf(
        "loop: %s cycles, deadline misses %s before %s after, skipped periods %s before "
        "%s after, snapshots dropped %s; wake-up latency max %s us, cycle time max %s us; "
        "SCHED_FIFO %s; this machine's worst wake-up at that priority %.1f ms\n",
        loop1["cycles"].dump().c_str(), loop0["deadline_misses"].dump().c_str(),
        loop1["deadline_misses"].dump().c_str(), loop0["skipped_periods"].dump().c_str(),
        loop1["skipped_periods"].dump().c_str(), loop1["snapshots_dropped"].dump().c_str(),
        loop1["wake_latency_us"]["max"].dump().c_str(),
        loop1["cycle_time_us"]["max"].dump().c_str(), loop1["rt"]["fifo"].dump().c_str(),
        probe.worst_ms());
    std::fflush(stdout);

    EXPECT_EQ(cases, 1000 + 14 + 206 + 8 + 8 + 5 + 2);
    // The watcher got everything.
    EXPECT_GT(watcher.estimates(), static_cast<std::uint64_t>(abuse_s * 0.9 / 0.118))
        << "an estimate every cycle";
    EXPECT_EQ(watcher.seq_gaps, 0u);
    EXPECT_EQ(watcher.k_gaps, 0u);
    EXPECT_EQ(watcher.dropped, 0u);
    EXPECT_EQ(watcher.alarms, 0u) << "no false alarm from abuse";
    EXPECT_FALSE(watcher.closed);
    EXPECT_GT(st["clients"]["messages_dropped"].get<std::uint64_t>(), 0u) << "the slow one's";
    // The loop kept its schedule, unless the machine itself stalled for half a period.
    EXPECT_EQ(loop1["snapshots_dropped"], loop0["snapshots_dropped"]);
    const bool machine_stalled = probe.worst_ms() >= 0.5 * 118.0;
    for (const char* k : {"deadline_misses", "skipped_periods"})
        EXPECT_TRUE(loop1[k] == loop0[k] || machine_stalled)
            << k << ": " << loop0[k] << " before, " << loop1[k]
            << " after, while this machine never stalled more than " << probe.worst_ms() << " ms";
    // Descriptors all given back; memory bounded.
    EXPECT_TRUE(eventually([&] { return d_->fds() == fds0; }, 10.0)) << d_->fds() << " vs " << fds0;
#if defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer keeps freed memory in quarantine (256 MiB by default): RSS grows with
    // what is freed until it is full. Only a gross leak is visible through it; LeakSanitizer
    // checks leakd's exit instead (TearDown: exit code 0).
    constexpr long bound_kb = 400 * 1024, later_rounds_kb = 400 * 1024;
#elif defined(__SANITIZE_THREAD__)
    // ThreadSanitizer shadows each touched byte of the application with 4 and its allocator
    // reuses freed memory late: the plain bounds, 4 times over.
    constexpr long bound_kb = 64 * 1024, later_rounds_kb = 8 * 1024;
#else
    constexpr long bound_kb = 16 * 1024, later_rounds_kb = 2 * 1024;
#endif
    EXPECT_LT(rss.back() - rss0, bound_kb) << "RSS grew from " << rss0 << " kB to " << rss.back();
    EXPECT_LT(rss.back() - rss.front(), later_rounds_kb)
        << "the rounds after the first grew RSS from " << rss.front() << " kB to " << rss.back();
}

}  // namespace
