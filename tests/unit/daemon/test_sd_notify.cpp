// systemd's notify protocol against a real notify socket: READY=1 once the first cycle ran,
// STATUS= lines, WATCHDOG=1 only while the real-time heartbeat advances, STOPPING=1.

#include <chrono>
#include <cstdlib>
#include <string>
#include <sys/socket.h>
#include <sys/un.h>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "daemon_test_support.hpp"
#include "leakd/daemon/systemd_notifier.hpp"

using namespace leakd;
using testing::HasSubstr;

namespace {

/// A datagram socket bound where NOTIFY_SOCKET points, as systemd has it.
class NotifySocket {
  public:
    explicit NotifySocket(const std::string& path) : path_(path) {
        fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
        sockaddr_un a{};
        a.sun_family = AF_UNIX;
        std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
        bound_ = ::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
        timeval tv{0, 100'000};
        setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    }
    ~NotifySocket() { ::close(fd_); }
    [[nodiscard]] bool bound() const { return bound_; }
    /// Datagrams received within `seconds`.
    std::vector<std::string> receive(double seconds) {
        std::vector<std::string> out;
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (std::chrono::steady_clock::now() < end) {
            char buf[4096];
            const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
            if (n > 0) out.emplace_back(buf, static_cast<std::size_t>(n));
        }
        return out;
    }
    /// Waits for a datagram containing `what`; returns it, or "".
    std::string wait_for(const std::string& what, double seconds) {
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (std::chrono::steady_clock::now() < end)
            for (const auto& m : receive(0.1))
                if (m.find(what) != std::string::npos) return m;
        return "";
    }

  private:
    std::string path_;
    int fd_ = -1;
    bool bound_ = false;
};

int count(const std::vector<std::string>& msgs, const std::string& what) {
    int n = 0;
    for (const auto& m : msgs)
        n += m.find(what) != std::string::npos;
    return n;
}

TEST(SdNotify, ReadyStatusWatchdogWhileTheLoopRunsAndStopping) {
    test::TempDir dir;
    NotifySocket notify(dir / "notify.sock");
    ASSERT_TRUE(notify.bound());
    ::setenv("NOTIFY_SOCKET", (dir / "notify.sock").c_str(), 1);
    ::setenv("WATCHDOG_USEC", "200000", 1);  // a ping every 0.1 s
    const std::string cfg =
        test::write_config(dir, [](YAML::Node& r) { r["daemon"]["status_period_s"] = 0.2; });
    {
        // The real clock, a hundred times faster than the plant: 1.18 ms cycles.
        test::RunningDaemon d(test::options(dir, cfg, /*simulated=*/false, 100.0));
        const std::string ready = notify.wait_for("READY=1", 10);
        ASSERT_FALSE(ready.empty()) << "no READY=1";
        EXPECT_THAT(ready, HasSubstr("STATUS="));
        EXPECT_THAT(ready, HasSubstr("cycles"));

        auto running = notify.receive(1.0);
        EXPECT_GE(count(running, "WATCHDOG=1"), 5) << "pings while the loop cycles";
        EXPECT_GE(count(running, "STATUS="), 2);
        EXPECT_THAT(notify.wait_for("STATUS=", 2), HasSubstr("worst wake-up latency"));

        // The loop stalls (a DAQ read that never returns): the pings stop, so systemd's
        // watchdog would restart leakd.
        ASSERT_NE(d.fake, nullptr);
        d.fake->stall = true;
        (void)notify.receive(0.3);  // a ping may already be on its way
        const auto stalled = notify.receive(1.0);
        EXPECT_EQ(count(stalled, "WATCHDOG=1"), 0);
        d.fake->stall = false;
        EXPECT_FALSE(notify.wait_for("WATCHDOG=1", 2).empty()) << "pings resume with the loop";
        EXPECT_EQ(d.stop(), 0);
    }
    EXPECT_FALSE(notify.wait_for("STOPPING=1", 2).empty());
    ::unsetenv("NOTIFY_SOCKET");  // sd_notify reads it at every call: only now
    ::unsetenv("WATCHDOG_USEC");
}

TEST(SdNotify, WithoutNotifySocketNothingIsSent) {
    ::unsetenv("NOTIFY_SOCKET");
    daemon::SystemdNotifier n;
    EXPECT_FALSE(n.enabled());
    EXPECT_FALSE(n.watchdog(1e9, 1));
    EXPECT_EQ(n.pings(), 0u);
}

}  // namespace
