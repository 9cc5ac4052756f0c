// The Modbus server never harms the loop (issue 15 §4, docs/scada.md "Robustness"): the real
// leakd on SimDaq on the real clock at the plant's own 118 ms period, its Modbus port abused at
// once by garbage frames, MBAP headers cut short, a thousand connect/disconnect cycles, a client
// that never reads its replies and one client more than modbus.max_clients. Meanwhile a
// well-behaved poller is answered every time with a moving heartbeat, the socket answers, and
// no deadline is missed (unless this machine itself stalled for half a period).

#include <atomic>
#include <chrono>
#include <cstdio>
#include <modbus/modbus.h>
#include <poll.h>
#include <random>
#include <string>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "leakd_process.hpp"
#include "tcp_connect.hpp"

using json = nlohmann::json;
using leakd::hil::Leakd;
using leakd::hil::LeakdArgs;
using leakd::hil::TempDir;
using Clock = std::chrono::steady_clock;

using leakd::test::tcp_connect_loopback;

namespace {

/// The worst oversleep of a 10 ms sleep in this process: how much the machine stalled.
class StallProbe {
  public:
    StallProbe()
        : thread_([this] {
              while (!stop_) {
                  const auto t0 = Clock::now();
                  std::this_thread::sleep_for(std::chrono::milliseconds(10));
                  const double late =
                      std::chrono::duration<double, std::milli>(Clock::now() - t0).count() - 10.0;
                  if (late > worst_ms_) worst_ms_ = late;
              }
          }) {}
    ~StallProbe() {
        stop_ = true;
        thread_.join();
    }
    StallProbe(const StallProbe&) = delete;
    StallProbe& operator=(const StallProbe&) = delete;
    [[nodiscard]] double worst_ms() const { return worst_ms_; }

  private:
    std::atomic<bool> stop_{false};
    std::atomic<double> worst_ms_{0.0};
    std::thread thread_;
};

TEST(ModbusAbuse, NoClientHarmsTheLoopOrTheOthers) {
    TempDir dir;
    constexpr int max_clients = 4;
    Leakd d(dir, LeakdArgs{.scenario = "leak-free-day.yaml",
                           .simulated_clock = false,
                           .extra = {"--time-scale", "1", "--set", "modbus.enabled=true", "--set",
                                     "modbus.port=0", "--set",
                                     "modbus.max_clients=" + std::to_string(max_clients), "--set",
                                     "modbus.idle_timeout_s=1"}});
    const int port = leakd::hil::logged_modbus_port(d);
    ASSERT_GT(port, 0) << leakd::hil::read_text(d.log);
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const json before = d.status();
    ASSERT_TRUE(before.is_object());
    StallProbe probe;

    // The well-behaved poller: every 100 ms, the state, flags and heartbeat.
    std::atomic<bool> stop{false};
    std::atomic<int> polls{0}, failures{0}, heartbeat_changes{0};
    std::thread poller([&] {
        modbus_t* ctx = modbus_new_tcp("127.0.0.1", port);
        modbus_set_response_timeout(ctx, 1, 0);
        if (modbus_connect(ctx) != 0) {
            failures = 1000;
            modbus_free(ctx);
            return;
        }
        int last = -1;
        while (!stop) {
            std::uint16_t r[3] = {};
            if (modbus_read_input_registers(ctx, 0, 3, r) == 3) {
                if (last >= 0 && r[2] != last) ++heartbeat_changes;
                last = r[2];
            } else {
                ++failures;
            }
            ++polls;
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        modbus_close(ctx);
        modbus_free(ctx);
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // it holds its place

    const auto t0 = Clock::now();
    // 1. Garbage: random bytes, an HTTP request, a TLS hello's first bytes.
    std::mt19937 rng(15);
    int garbage_closed = 0;
    for (int i = 0; i < 20; ++i) {
        const int fd = tcp_connect_loopback(port);
        if (fd < 0) continue;
        std::string junk = i % 3 == 0   ? std::string("GET / HTTP/1.1\r\n\r\n")
                           : i % 3 == 1 ? std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc", 9)
                                        : std::string(64, '\0');
        if (i % 3 == 2)
            for (auto& ch : junk)
                ch = static_cast<char>(rng() | 0x80);  // never a zero protocol id
        (void)::send(fd, junk.data(), junk.size(), MSG_NOSIGNAL);
        pollfd p{fd, POLLIN, 0};
        char buf[64];
        if (::poll(&p, 1, 2000) == 1 && ::recv(fd, buf, sizeof buf, 0) <= 0) ++garbage_closed;
        ::close(fd);
    }
    // 2. Headers cut short, held open (closed by the idle timeout, 1 s here).
    std::vector<int> cut;
    for (int i = 0; i < 2; ++i) {
        const int fd = tcp_connect_loopback(port);
        const unsigned char header[] = {0, 1, 0, 0, 0};
        (void)::send(fd, header, sizeof header, MSG_NOSIGNAL);
        cut.push_back(fd);
    }
    // 3. A thousand connect/disconnect cycles.
    int connected = 0;
    for (int i = 0; i < 1000; ++i) {
        const int fd = tcp_connect_loopback(port);
        if (fd >= 0) {
            ++connected;
            ::close(fd);
        }
    }
    // 4. A client that never reads: pipelined requests until the server gives up on it.
    const int greedy = tcp_connect_loopback(port, 4096);
    const unsigned char req[] = {0, 9, 0, 0, 0, 6, 1, 4, 0, 0, 0, 100};
    bool greedy_closed = false;
    const auto greedy_end = Clock::now() + std::chrono::seconds(10);
    while (!greedy_closed && Clock::now() < greedy_end) {
        if (::send(greedy, req, sizeof req, MSG_DONTWAIT | MSG_NOSIGNAL) < 0) {
            if (errno != EAGAIN) greedy_closed = true;
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
    }
    ::close(greedy);
    // 5. max_clients + 1: the poller and the cut ones hold 3; one more fits, the next is closed.
    for (int fd : cut)
        ::close(fd);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::vector<int> held;
    for (int i = 0; i < max_clients - 1; ++i)
        held.push_back(tcp_connect_loopback(port));
    const int extra = tcp_connect_loopback(port);
    char buf[8];
    pollfd p{extra, POLLIN, 0};
    const bool extra_closed = ::poll(&p, 1, 2000) == 1 && ::recv(extra, buf, sizeof buf, 0) <= 0;
    ::close(extra);
    for (int fd : held)
        ::close(fd);
    const double abuse_s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::this_thread::sleep_for(std::chrono::seconds(1));
    stop = true;
    poller.join();

    const json after = d.status();
    ASSERT_TRUE(after.is_object()) << "the socket answers after the abuse";
    std::printf(
        "abuse %.1f s: garbage closed %d/20, %d/1000 connections, never-reading client closed "
        "%d, client %d closed %d; poller %d polls, %d failures, heartbeat moved %d times; "
        "deadline misses %s before %s after, skipped %s before %s after; worst stall %.1f ms\n",
        abuse_s, garbage_closed, connected, greedy_closed, max_clients + 1, extra_closed,
        polls.load(), failures.load(), heartbeat_changes.load(),
        before["loop"]["deadline_misses"].dump().c_str(),
        after["loop"]["deadline_misses"].dump().c_str(),
        before["loop"]["skipped_periods"].dump().c_str(),
        after["loop"]["skipped_periods"].dump().c_str(), probe.worst_ms());
    EXPECT_EQ(garbage_closed, 20);
    EXPECT_EQ(connected, 1000);
    EXPECT_TRUE(greedy_closed);
    EXPECT_TRUE(extra_closed);
    EXPECT_EQ(failures.load(), 0) << "the poller was answered every time";
    EXPECT_GE(heartbeat_changes.load(), polls.load() / 2);
    const bool machine_stalled = probe.worst_ms() >= 0.5 * 118.0;
    for (const char* k : {"deadline_misses", "skipped_periods"})
        EXPECT_TRUE(after["loop"][k] == before["loop"][k] || machine_stalled)
            << k << ": " << before["loop"][k] << " before, " << after["loop"][k] << " after";
    EXPECT_EQ(d.terminate(), 0);
}

}  // namespace
