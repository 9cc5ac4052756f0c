// The Modbus server in-process, against libmodbus' own client and raw sockets: it serves the
// published image, flags it stale, hands coil writes over as commands and answers their
// verdicts, refuses register writes, and no client — garbage, a header cut short, one too many,
// one that never reads, a thousand that connect and go — stalls the others
// (docs/scada.md "Robustness").

#include <atomic>
#include <cerrno>
#include <chrono>
#include <modbus/modbus.h>
#include <poll.h>
#include <string>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "leakd/daemon/modbus_server.hpp"
#include "leakd/daemon/recorder.hpp"
#include "tcp_connect.hpp"

using leakd::test::tcp_connect_loopback;

namespace {

namespace map = leakd::daemon::modbus_map;
using leakd::daemon::ModbusServer;
using Clock = std::chrono::steady_clock;

leakd::common::ModbusConfig config(int max_clients = 4, double idle_s = 30.0) {
    leakd::common::ModbusConfig c;
    c.enabled = true;
    c.port = 0;
    c.max_clients = max_clients;
    c.idle_timeout_s = idle_s;
    return c;
}

map::Image image_with_state(std::uint16_t state) {
    map::Image im;
    im.registers[map::state] = state;
    im.registers[map::heartbeat] = 77;
    im.registers[map::first_valve] = 0x4248;  // 50.0f, high word
    im.discrete[map::flag_alarm] = 1;
    return im;
}

/// libmodbus' client, connected.
struct MbClient {
    modbus_t* ctx = nullptr;
    explicit MbClient(int port) {
        ctx = modbus_new_tcp("127.0.0.1", port);
        modbus_set_response_timeout(ctx, 2, 0);
        if (modbus_connect(ctx) != 0) {
            modbus_free(ctx);
            ctx = nullptr;
        }
    }
    ~MbClient() {
        if (ctx) {
            modbus_close(ctx);
            modbus_free(ctx);
        }
    }
    MbClient(const MbClient&) = delete;
    MbClient& operator=(const MbClient&) = delete;
    /// The state register, or -1.
    int state() {
        std::uint16_t r = 0;
        return modbus_read_input_registers(ctx, map::state, 1, &r) == 1 ? r : -1;
    }
};

/// True when the server closed the connection within `timeout_s` (whatever it sent first).
bool closed_by_server(int fd, double timeout_s) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    char buf[512];
    while (Clock::now() < end) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 50) == 1) {
            const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
            if (n <= 0) return true;
        }
    }
    return false;
}

/// The supervisor's part: takes commands and answers each with `verdict`.
class FakeSupervisor {
  public:
    FakeSupervisor(ModbusServer& server, ModbusServer::Verdict verdict)
        : server_(server), verdict_(verdict), thread_([this] { run(); }) {}
    ~FakeSupervisor() {
        stop_ = true;
        thread_.join();
    }
    FakeSupervisor(const FakeSupervisor&) = delete;
    FakeSupervisor& operator=(const FakeSupervisor&) = delete;
    std::vector<ModbusServer::Command> seen() {
        std::lock_guard lock(m_);
        return seen_;
    }

  private:
    void run() {
        while (!stop_) {
            pollfd p{server_.command_fd(), POLLIN, 0};
            if (::poll(&p, 1, 20) != 1) continue;
            for (const auto& c : server_.take_commands()) {
                {
                    std::lock_guard lock(m_);
                    seen_.push_back(c);
                }
                server_.answer(c.token, verdict_);
            }
        }
    }
    ModbusServer& server_;
    ModbusServer::Verdict verdict_;
    std::atomic<bool> stop_{false};
    std::mutex m_;
    std::vector<ModbusServer::Command> seen_;
    std::thread thread_;
};

TEST(ModbusServer, ServesThePublishedImageAndFlagsItStale) {
    ModbusServer server(config(), 3, 0.3);
    server.start();
    ASSERT_GT(server.port(), 0);
    MbClient c(server.port());
    ASSERT_NE(c.ctx, nullptr);
    std::uint16_t r[map::input_register_count] = {};
    // Nothing published yet: stale.
    ASSERT_EQ(modbus_read_input_registers(c.ctx, 0, 4, r), 4);
    EXPECT_TRUE(r[map::flags] & (1u << map::flag_stale));

    server.publish(image_with_state(3), leakd::daemon::monotonic_s());
    ASSERT_EQ(modbus_read_input_registers(c.ctx, 0, map::input_register_count, r),
              static_cast<int>(map::input_register_count));
    EXPECT_EQ(r[map::state], 3);
    EXPECT_EQ(r[map::heartbeat], 77);
    EXPECT_FALSE(r[map::flags] & (1u << map::flag_stale));
    EXPECT_EQ(modbus_get_float_abcd(&r[map::first_valve]), 50.0f);
    // The holding registers mirror the input registers.
    std::uint16_t h[4] = {};
    ASSERT_EQ(modbus_read_registers(c.ctx, 0, 4, h), 4);
    EXPECT_EQ(h[map::state], 3);
    std::uint8_t bits[map::discrete_input_count] = {};
    ASSERT_EQ(modbus_read_input_bits(c.ctx, 0, map::discrete_input_count, bits),
              static_cast<int>(map::discrete_input_count));
    EXPECT_EQ(bits[map::flag_alarm], 1);
    EXPECT_EQ(bits[map::flag_stale], 0);
    // Beyond the map: an exception, and the connection stays.
    EXPECT_EQ(modbus_read_input_registers(c.ctx, map::input_register_count, 1, r), -1);
    EXPECT_EQ(errno, EMBXILADD);
    EXPECT_EQ(c.state(), 3);

    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    ASSERT_EQ(modbus_read_input_registers(c.ctx, 0, 4, r), 4);
    EXPECT_TRUE(r[map::flags] & (1u << map::flag_stale));
    ASSERT_EQ(modbus_read_input_bits(c.ctx, map::flag_stale, 1, bits), 1);
    EXPECT_EQ(bits[0], 1);
}

TEST(ModbusServer, RegistersAreReadOnlyAndOtherUnitsAreNotAnswered) {
    ModbusServer server(config(), 3, 10.0);
    server.start();
    MbClient c(server.port());
    ASSERT_NE(c.ctx, nullptr);
    EXPECT_EQ(modbus_write_register(c.ctx, 0, 5), -1);
    EXPECT_EQ(errno, EMBXILFUN);
    const std::uint16_t v[2] = {1, 2};
    EXPECT_EQ(modbus_write_registers(c.ctx, 0, 2, v), -1);
    EXPECT_EQ(errno, EMBXILFUN);
    modbus_set_slave(c.ctx, 9);
    std::uint16_t r = 0;
    EXPECT_EQ(modbus_read_input_registers(c.ctx, 0, 1, &r), -1);
    EXPECT_EQ(errno, EMBXGTAR);
    modbus_set_slave(c.ctx, 255);  // the "any unit" of Modbus TCP
    EXPECT_EQ(modbus_read_input_registers(c.ctx, 0, 1, &r), 1);
}

TEST(ModbusServer, CoilWritesAreCommandsAnsweredWithTheirVerdict) {
    ModbusServer server(config(), 3, 10.0);
    server.start();
    MbClient c(server.port());
    ASSERT_NE(c.ctx, nullptr);
    {
        FakeSupervisor sup(server, ModbusServer::Verdict::done);
        EXPECT_EQ(modbus_write_bit(c.ctx, map::coil_acknowledge, 1), 1);
        EXPECT_EQ(modbus_write_bit(c.ctx, map::first_valve_coil + 1, 1), 1);
        EXPECT_EQ(modbus_write_bit(c.ctx, map::first_valve_coil + 1, 0), 1);
        const std::uint8_t one = 1;
        EXPECT_EQ(modbus_write_bits(c.ctx, map::coil_rearm, 1, &one), 1);  // function 15
        EXPECT_EQ(modbus_write_bit(c.ctx, map::coil_rearm, 0), 1);         // 0 asks nothing
        const auto seen = sup.seen();
        ASSERT_EQ(seen.size(), 4u);
        EXPECT_EQ(seen[0].kind, ModbusServer::CommandKind::ack);
        EXPECT_EQ(seen[1].kind, ModbusServer::CommandKind::valve_open);
        EXPECT_EQ(seen[1].output, 1);
        EXPECT_EQ(seen[2].kind, ModbusServer::CommandKind::valve_close);
        EXPECT_EQ(seen[3].kind, ModbusServer::CommandKind::rearm);
        EXPECT_EQ(seen[0].peer.ss_family, AF_INET);
        // A valve coil beyond the outputs driven, several coils at once: refused here.
        EXPECT_EQ(modbus_write_bit(c.ctx, map::first_valve_coil + 3, 1), -1);
        EXPECT_EQ(errno, EMBXILADD);
        const std::uint8_t two[2] = {1, 1};
        EXPECT_EQ(modbus_write_bits(c.ctx, map::coil_acknowledge, 2, two), -1);
        EXPECT_EQ(errno, EMBXILVAL);
        EXPECT_EQ(sup.seen().size(), 4u);
    }
    {
        FakeSupervisor sup(server, ModbusServer::Verdict::not_permitted);
        EXPECT_EQ(modbus_write_bit(c.ctx, map::coil_acknowledge, 1), -1);
        EXPECT_EQ(errno, EMBXILFUN);
    }
    {
        FakeSupervisor sup(server, ModbusServer::Verdict::refused);
        EXPECT_EQ(modbus_write_bit(c.ctx, map::coil_acknowledge, 1), -1);
        EXPECT_EQ(errno, EMBXSFAIL);
    }
}

TEST(ModbusServer, AClientWaitingForItsVerdictStallsNoOther) {
    ModbusServer server(config(), 3, 10.0);
    server.start();
    server.publish(image_with_state(1), leakd::daemon::monotonic_s());
    // Nobody answers this one's command for now.
    std::thread waiting([&] {
        MbClient a(server.port());
        EXPECT_EQ(modbus_write_bit(a.ctx, map::coil_acknowledge, 1), 1);
    });
    MbClient b(server.port());
    ASSERT_NE(b.ctx, nullptr);
    pollfd p{server.command_fd(), POLLIN, 0};
    ASSERT_EQ(::poll(&p, 1, 2000), 1);
    const auto cmds = server.take_commands();
    ASSERT_EQ(cmds.size(), 1u);
    EXPECT_EQ(b.state(), 1);
    server.answer(cmds[0].token, ModbusServer::Verdict::done);
    waiting.join();
}

TEST(ModbusServer, GarbageAndACutHeaderStallNobody) {
    ModbusServer server(config(8, 0.5), 3, 10.0);
    server.start();
    server.publish(image_with_state(1), leakd::daemon::monotonic_s());
    MbClient good(server.port());
    ASSERT_NE(good.ctx, nullptr);

    const int http = tcp_connect_loopback(server.port());
    const std::string get = "GET / HTTP/1.1\r\nHost: x\r\n\r\n";
    ASSERT_EQ(::send(http, get.data(), get.size(), 0), static_cast<ssize_t>(get.size()));
    EXPECT_TRUE(closed_by_server(http, 2.0)) << "not Modbus TCP: closed";
    ::close(http);

    // A frame whose length is out of range, and one that announces more than it sends.
    const int bad_len = tcp_connect_loopback(server.port());
    const unsigned char too_long[] = {0, 1, 0, 0, 0x10, 0x00, 1, 4};
    ::send(bad_len, too_long, sizeof too_long, 0);
    EXPECT_TRUE(closed_by_server(bad_len, 2.0));
    ::close(bad_len);

    const int cut = tcp_connect_loopback(server.port());
    const unsigned char header[] = {0, 1, 0};  // an MBAP header cut short
    ::send(cut, header, sizeof header, 0);
    const auto t0 = Clock::now();
    EXPECT_EQ(good.state(), 1);
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 0.2);
    const int half = tcp_connect_loopback(server.port());
    const unsigned char partial[] = {0, 2, 0, 0, 0, 6, 1, 4, 0};  // 3 of the PDU's 5 bytes
    ::send(half, partial, sizeof partial, 0);
    EXPECT_EQ(good.state(), 1);
    // Both are closed by the idle timeout (0.5 s here), and so is the good client, idle
    // meanwhile: a new one follows.
    EXPECT_TRUE(closed_by_server(cut, 3.0));
    EXPECT_TRUE(closed_by_server(half, 3.0));
    ::close(cut);
    ::close(half);
    MbClient next(server.port());
    EXPECT_EQ(next.state(), 1);

    // A PDU of the wrong length for its function: an exception, not a read past the frame.
    const int shorty = tcp_connect_loopback(server.port());
    const unsigned char short_read[] = {0, 3, 0, 0, 0, 3, 1, 4, 0};
    ::send(shorty, short_read, sizeof short_read, 0);
    unsigned char rsp[16] = {};
    pollfd p{shorty, POLLIN, 0};
    ASSERT_EQ(::poll(&p, 1, 2000), 1);
    ASSERT_EQ(::recv(shorty, rsp, sizeof rsp, 0), 9);
    EXPECT_EQ(rsp[7], 0x84);
    EXPECT_EQ(rsp[8], 0x03);
    ::close(shorty);
    EXPECT_EQ(next.state(), 1);
}

TEST(ModbusServer, OneClientTooManyIsClosedAtOnce) {
    ModbusServer server(config(2), 3, 10.0);
    server.start();
    server.publish(image_with_state(4), leakd::daemon::monotonic_s());
    MbClient a(server.port()), b(server.port());
    ASSERT_EQ(a.state(), 4);
    ASSERT_EQ(b.state(), 4);
    const int third = tcp_connect_loopback(server.port());
    ASSERT_GE(third, 0);
    EXPECT_TRUE(closed_by_server(third, 2.0));
    ::close(third);
    EXPECT_EQ(a.state(), 4);
    EXPECT_EQ(b.state(), 4);
    EXPECT_EQ(server.clients(), 2u);
}

TEST(ModbusServer, AClientThatNeverReadsIsClosedAndTheOthersServed) {
    ModbusServer server(config(), 3, 10.0);
    server.start();
    server.publish(image_with_state(2), leakd::daemon::monotonic_s());
    MbClient good(server.port());
    const int greedy = tcp_connect_loopback(server.port(), 4096);
    // Requests for 100 registers each (a 209-byte reply), sent and never read.
    const unsigned char req[] = {0, 9, 0, 0, 0, 6, 1, 4, 0, 0, 0, 100};
    const auto end = Clock::now() + std::chrono::seconds(10);
    bool closed = false;
    std::size_t sent = 0;
    while (Clock::now() < end && !closed) {
        for (int i = 0; i < 100; ++i)
            if (::send(greedy, req, sizeof req, MSG_DONTWAIT | MSG_NOSIGNAL) < 0) {
                if (errno != EAGAIN) closed = true;
                break;
            } else {
                ++sent;
            }
        EXPECT_EQ(good.state(), 2);
        pollfd p{greedy, POLLRDHUP, 0};
        if (::poll(&p, 1, 5) == 1 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR))) closed = true;
    }
    std::string notes;
    for (const auto& n : server.take_notes())
        notes += n.text + "\n";
    EXPECT_TRUE(closed) << "after " << sent << " requests; " << notes;
    ::close(greedy);
    EXPECT_EQ(good.state(), 2);
}

TEST(ModbusServer, AThousandConnectionsComeAndGo) {
    ModbusServer server(config(4), 3, 10.0);
    server.start();
    server.publish(image_with_state(1), leakd::daemon::monotonic_s());
    MbClient good(server.port());
    for (int i = 0; i < 1000; ++i) {
        const int fd = tcp_connect_loopback(server.port());
        ASSERT_GE(fd, 0) << "connection " << i;
        ::close(fd);
        if (i % 100 == 0) {
            EXPECT_EQ(good.state(), 1);
        }
    }
    EXPECT_EQ(good.state(), 1);
    const auto end = Clock::now() + std::chrono::seconds(5);
    while (server.clients() > 1 && Clock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_EQ(server.clients(), 1u);
    EXPECT_FALSE(server.take_notes().empty());
}

TEST(ModbusServer, APortInUseIsAnErrorNamingIt) {
    ModbusServer first(config(), 3, 10.0);
    first.start();
    auto c = config();
    c.port = first.port();
    ModbusServer second(c, 3, 10.0);
    try {
        second.start();
        FAIL() << "bound twice";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("127.0.0.1 port " + std::to_string(c.port)),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
