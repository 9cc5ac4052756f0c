#include "leakd/daemon/modbus_server.hpp"

#include <algorithm>
#include <arpa/inet.h>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <modbus/modbus.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <stdexcept>
#include <sys/eventfd.h>
#include <system_error>
#include <unistd.h>
#include <utility>

#include "leakd/daemon/modbus_allow_list.hpp"
#include "leakd/daemon/recorder.hpp"

namespace leakd::daemon {
namespace {

constexpr std::size_t mbap_size = 7;           // transaction, protocol, length, unit
constexpr std::size_t max_adu = 260;           // MODBUS_TCP_MAX_ADU_LENGTH
constexpr std::size_t frames_per_wakeup = 16;  // then the other clients' turn
constexpr std::size_t max_notes = 256;         // beyond: counted, told once
constexpr std::uint8_t exception_illegal_function = 0x01;
constexpr std::uint8_t exception_illegal_value = 0x03;
constexpr std::uint8_t exception_gateway_target = 0x0b;

std::uint16_t be16(const std::uint8_t* p) {
    return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

}  // namespace

struct ModbusServer::Libmodbus {
    modbus_t* ctx = nullptr;
    modbus_mapping_t* map = nullptr;
    ~Libmodbus() {
        if (map) modbus_mapping_free(map);
        if (ctx) modbus_free(ctx);
    }
};

struct ModbusServer::Client {
    int fd = -1;
    std::uint64_t id = 0;
    sockaddr_storage peer{};
    std::string who;
    std::array<std::uint8_t, max_adu> in{};
    std::size_t size = 0;
    double last_request_s = 0.0;
    std::uint64_t awaiting = 0;  ///< a command's token: no frame is read until its verdict
    std::array<std::uint8_t, max_adu> held{};  ///< the command's request
    std::size_t held_size = 0;
    bool closed = false;
};

ModbusServer::ModbusServer(const common::ModbusConfig& config, std::size_t valve_count,
                           double stale_after_s)
    : config_(config),
      valve_count_(std::min(valve_count, hal::max_outputs)),
      stale_after_s_(stale_after_s),
      mb_(std::make_unique<Libmodbus>()) {}

ModbusServer::~ModbusServer() {
    stop();
    if (wake_fd_ >= 0) ::close(wake_fd_);
    if (command_fd_ >= 0) ::close(command_fd_);
}

void ModbusServer::start() {
    const std::string where = config_.listen + " port " + std::to_string(config_.port);
    sockaddr_storage addr{};
    socklen_t len = 0;
    const bool v6 = config_.listen.find(':') != std::string::npos;
    if (v6) {
        auto& a = reinterpret_cast<sockaddr_in6&>(addr);
        a.sin6_family = AF_INET6;
        a.sin6_port = htons(static_cast<std::uint16_t>(config_.port));
        if (::inet_pton(AF_INET6, config_.listen.c_str(), &a.sin6_addr) != 1)
            throw std::runtime_error("modbus.listen: '" + config_.listen + "' is not an address");
        len = sizeof a;
    } else {
        auto& a = reinterpret_cast<sockaddr_in&>(addr);
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<std::uint16_t>(config_.port));
        if (::inet_pton(AF_INET, config_.listen.c_str(), &a.sin_addr) != 1)
            throw std::runtime_error("modbus.listen: '" + config_.listen + "' is not an address");
        len = sizeof a;
    }
    listen_fd_ = ::socket(v6 ? AF_INET6 : AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0)
        throw std::runtime_error("modbus: socket: " + std::system_category().message(errno));
    const int one = 1, zero = 0;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (v6) ::setsockopt(listen_fd_, IPPROTO_IPV6, IPV6_V6ONLY, &zero, sizeof zero);
    if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), len) != 0 ||
        ::listen(listen_fd_, 64) != 0) {
        const int e = errno;
        ::close(listen_fd_);
        listen_fd_ = -1;
        throw std::runtime_error(
            "modbus: cannot listen on " + where + ": " + std::system_category().message(e) +
            (e == EACCES ? " (a port below 1024 needs CAP_NET_BIND_SERVICE, docs/scada.md)" : ""));
    }
    sockaddr_storage bound{};
    socklen_t bound_len = sizeof bound;
    ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&bound), &bound_len);
    port_ = bound.ss_family == AF_INET6
                ? ntohs(reinterpret_cast<const sockaddr_in6&>(bound).sin6_port)
                : ntohs(reinterpret_cast<const sockaddr_in&>(bound).sin_port);

    wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    command_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    // libmodbus builds and sends the replies; the sockets are ours (modbus_set_socket).
    mb_->ctx = modbus_new_tcp("127.0.0.1", config_.port);
    mb_->map = modbus_mapping_new(static_cast<int>(modbus_map::coil_count),
                                  static_cast<int>(modbus_map::discrete_input_count),
                                  static_cast<int>(modbus_map::input_register_count),
                                  static_cast<int>(modbus_map::input_register_count));
    if (wake_fd_ < 0 || command_fd_ < 0 || !mb_->ctx || !mb_->map)
        throw std::runtime_error("modbus: cannot set up the server: " +
                                 std::system_category().message(errno));
    stopping_ = false;
    thread_ = std::thread([this] { run(); });
}

void ModbusServer::stop() {
    if (!thread_.joinable()) return;
    stopping_ = true;
    wake(wake_fd_);
    thread_.join();
    for (auto& c : clients_)
        if (c->fd >= 0) ::close(c->fd);
    clients_.clear();
    client_count_ = 0;
    if (listen_fd_ >= 0) ::close(listen_fd_);
    listen_fd_ = -1;
}

void ModbusServer::wake(int fd) {
    const std::uint64_t one = 1;
    if (fd >= 0) (void)!::write(fd, &one, sizeof one);
}

// ---- the supervisor's side ----------------------------------------------------------------

void ModbusServer::publish(const modbus_map::Image& image, double wall_s) {
    std::lock_guard lock(mutex_);
    image_ = image;
    image_wall_s_ = wall_s;
}

std::vector<ModbusServer::Command> ModbusServer::take_commands() {
    std::uint64_t v = 0;
    if (command_fd_ >= 0) (void)!::read(command_fd_, &v, sizeof v);
    std::lock_guard lock(mutex_);
    return std::exchange(commands_, {});
}

void ModbusServer::answer(std::uint64_t token, Verdict v) {
    {
        std::lock_guard lock(mutex_);
        verdicts_.emplace_back(token, v);
    }
    wake(wake_fd_);
}

std::vector<ModbusServer::Note> ModbusServer::take_notes() {
    std::lock_guard lock(mutex_);
    if (notes_dropped_ > 0) {
        notes_.push_back({true, std::to_string(notes_dropped_) + " more notes not logged"});
        notes_dropped_ = 0;
    }
    return std::exchange(notes_, {});
}

void ModbusServer::note(bool warning, std::string text) {
    std::lock_guard lock(mutex_);
    if (notes_.size() >= max_notes)
        ++notes_dropped_;
    else
        notes_.push_back({warning, std::move(text)});
}

// ---- the server thread --------------------------------------------------------------------

void ModbusServer::run() {
    std::vector<pollfd> fds;
    while (!stopping_) {
        const double now = monotonic_s();
        const bool accepting = now >= accept_paused_until_;
        fds.clear();
        fds.push_back({listen_fd_, static_cast<short>(accepting ? POLLIN : 0), 0});
        fds.push_back({wake_fd_, POLLIN, 0});
        double next_idle = accepting ? now + 1.0 : accept_paused_until_;
        for (auto& c : clients_) {
            fds.push_back({c->fd, static_cast<short>(c->awaiting ? 0 : POLLIN), 0});
            next_idle = std::min(next_idle, c->last_request_s + config_.idle_timeout_s);
        }
        const int timeout_ms =
            static_cast<int>(std::clamp(std::ceil((next_idle - now) * 1000.0), 1.0, 1000.0));
        const int n = ::poll(fds.data(), fds.size(), timeout_ms);
        if (n < 0 && errno != EINTR) break;
        if (stopping_) break;
        const double t = monotonic_s();
        if (fds[1].revents & POLLIN) {
            std::uint64_t v = 0;
            (void)!::read(wake_fd_, &v, sizeof v);
            apply_verdicts(t);
        }
        // The clients polled (those accepted below are polled from the next round on).
        const std::size_t polled = fds.size() - 2;
        for (std::size_t i = 0; i < polled && i < clients_.size(); ++i) {
            Client& c = *clients_[i];
            const short re = fds[2 + i].revents;
            if (c.closed) continue;
            if (re & (POLLERR | POLLNVAL)) {
                close_client(c, "connection error", false);
            } else if (re & (POLLIN | POLLHUP)) {
                read_client(c, t);
            }
        }
        for (auto& c : clients_)
            if (!c->closed && t - c->last_request_s > config_.idle_timeout_s)
                close_client(*c, "idle for " + std::to_string(config_.idle_timeout_s) + " s",
                             false);
        if (fds[0].revents & POLLIN) accept_all(t);
        std::erase_if(clients_, [](const std::unique_ptr<Client>& c) { return c->closed; });
        client_count_ = clients_.size();
    }
}

void ModbusServer::accept_all(double now) {
    for (;;) {
        sockaddr_storage peer{};
        socklen_t len = sizeof peer;
        const int fd = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&peer), &len,
                                 SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) {
            // Out of descriptors: the pending connection stays readable; without a pause the
            // poll would spin on it.
            if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) {
                accept_paused_until_ = now + 0.1;
                note(true, std::string("accept: ") + std::system_category().message(errno) +
                               "; paused for 0.1 s");
            }
            return;
        }
        const std::size_t open = static_cast<std::size_t>(std::count_if(
            clients_.begin(), clients_.end(), [](const auto& c) { return !c->closed; }));
        if (open >= static_cast<std::size_t>(config_.max_clients)) {
            ::close(fd);
            note(true, "client " + address_text(peer) +
                           " refused: " + std::to_string(config_.max_clients) +
                           " clients already (modbus.max_clients)");
            continue;
        }
        const int one = 1;
        ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        auto c = std::make_unique<Client>();
        c->fd = fd;
        c->id = next_client_++;
        c->peer = peer;
        c->who = address_text(peer);
        c->last_request_s = now;
        note(false, "client " + c->who + " connected (" + std::to_string(open + 1) + " of " +
                        std::to_string(config_.max_clients) + ")");
        clients_.push_back(std::move(c));
    }
}

void ModbusServer::read_client(Client& c, double now) {
    const ssize_t n = ::recv(c.fd, c.in.data() + c.size, c.in.size() - c.size, 0);
    if (n == 0) return close_client(c, "closed by the client", false);
    if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
        return close_client(c, std::string("read: ") + std::system_category().message(errno),
                            false);
    }
    c.size += static_cast<std::size_t>(n);
    process_frames(c, now);
}

void ModbusServer::process_frames(Client& c, double now) {
    for (std::size_t k = 0; k < frames_per_wakeup && !c.closed && !c.awaiting; ++k) {
        if (c.size < mbap_size) return;  // a header cut short waits (the idle timeout bounds it)
        const std::uint16_t protocol = be16(&c.in[2]);
        const std::uint16_t length = be16(&c.in[4]);  // unit id + PDU
        if (protocol != 0 || length < 2 || length > max_adu - 6)
            return close_client(c,
                                "not Modbus TCP (protocol " + std::to_string(protocol) +
                                    ", length " + std::to_string(length) + ")",
                                true);
        const std::size_t frame = 6 + std::size_t{length};
        if (c.size < frame) return;
        c.last_request_s = now;
        std::array<std::uint8_t, max_adu> req{};
        std::copy_n(c.in.begin(), frame, req.begin());
        std::copy(c.in.begin() + static_cast<std::ptrdiff_t>(frame),
                  c.in.begin() + static_cast<std::ptrdiff_t>(c.size), c.in.begin());
        c.size -= frame;
        handle_frame(c, req.data(), frame);
    }
}

void ModbusServer::handle_frame(Client& c, const std::uint8_t* req, std::size_t n) {
    const std::uint8_t unit = req[6];
    const std::uint8_t function = req[7];
    const std::size_t pdu = n - mbap_size;  // function code and data
    if (unit != config_.unit_id && unit != 0xff)
        return reply_exception(c, req, exception_gateway_target);
    switch (function) {
        case 0x01:  // read coils
        case 0x02:  // read discrete inputs
        case 0x03:  // read holding registers (the input registers, read-only)
        case 0x04:  // read input registers
            if (pdu != 5) return reply_exception(c, req, exception_illegal_value);
            return reply(c, req, n);
        case 0x05:  // write single coil
            if (pdu != 5) return reply_exception(c, req, exception_illegal_value);
            if (be16(req + 10) != 0xff00 && be16(req + 10) != 0x0000)
                return reply_exception(c, req, exception_illegal_value);
            return coil_write(c, req, n, be16(req + 8), be16(req + 10) == 0xff00);
        case 0x0f:  // write multiple coils: one at a time (docs/scada.md)
            if (pdu != 7 || be16(req + 10) != 1 || req[12] != 1)
                return reply_exception(c, req, exception_illegal_value);
            return coil_write(c, req, n, be16(req + 8), (req[13] & 1) != 0);
        case 0x11:  // report server id
            if (pdu != 1) return reply_exception(c, req, exception_illegal_value);
            return reply(c, req, n);
        default:  // register writes among them: the registers are read-only
            return reply_exception(c, req, exception_illegal_function);
    }
}

void ModbusServer::coil_write(Client& c, const std::uint8_t* req, std::size_t n,
                              std::uint16_t address, bool on) {
    Command cmd;
    cmd.peer = c.peer;
    if (address == modbus_map::coil_acknowledge || address == modbus_map::coil_rearm) {
        if (!on) return reply(c, req, n);  // writing 0 asks nothing
        cmd.kind = address == modbus_map::coil_acknowledge ? CommandKind::ack : CommandKind::rearm;
    } else if (address >= modbus_map::first_valve_coil &&
               address < modbus_map::first_valve_coil + valve_count_) {
        cmd.kind = on ? CommandKind::valve_open : CommandKind::valve_close;
        cmd.output = static_cast<std::uint8_t>(address - modbus_map::first_valve_coil);
    } else {
        return reply_exception(c, req, 0x02);
    }
    cmd.token = next_token_++;
    c.awaiting = cmd.token;
    std::copy_n(req, n, c.held.begin());
    c.held_size = n;
    {
        std::lock_guard lock(mutex_);
        commands_.push_back(cmd);
    }
    wake(command_fd_);
}

void ModbusServer::apply_verdicts(double now) {
    std::vector<std::pair<std::uint64_t, Verdict>> verdicts;
    {
        std::lock_guard lock(mutex_);
        verdicts.swap(verdicts_);
    }
    for (const auto& [token, verdict] : verdicts) {
        for (auto& c : clients_) {
            if (c->closed || c->awaiting != token) continue;
            c->awaiting = 0;
            if (verdict == Verdict::done)
                reply(*c, c->held.data(), c->held_size);
            else
                reply_exception(*c, c->held.data(), exception_for(verdict));
            process_frames(*c, now);  // what it sent meanwhile
        }
    }
}

void ModbusServer::reply(Client& c, const std::uint8_t* req, std::size_t n) {
    modbus_map::Image image;
    bool stale = false;
    {
        std::lock_guard lock(mutex_);
        image = image_;
        stale = image_wall_s_ < 0 || monotonic_s() - image_wall_s_ > stale_after_s_;
    }
    if (stale) modbus_map::mark_stale(image);
    auto* map = mb_->map;
    std::copy(image.registers.begin(), image.registers.end(), map->tab_input_registers);
    std::copy(image.registers.begin(), image.registers.end(), map->tab_registers);
    std::copy(image.discrete.begin(), image.discrete.end(), map->tab_input_bits);
    std::copy(image.coils.begin(), image.coils.end(), map->tab_bits);
    modbus_set_socket(mb_->ctx, c.fd);
    // A non-blocking send: a client that does not read its replies fills its buffers, the
    // send fails and the connection is closed; nobody waits for it.
    if (modbus_reply(mb_->ctx, req, static_cast<int>(n), map) < 0)
        close_client(c, std::string("reply not sent (") + modbus_strerror(errno) + ")", true);
}

void ModbusServer::reply_exception(Client& c, const std::uint8_t* req, std::uint8_t code) {
    modbus_set_socket(mb_->ctx, c.fd);
    if (modbus_reply_exception(mb_->ctx, req, code) < 0)
        close_client(c, std::string("reply not sent (") + modbus_strerror(errno) + ")", true);
}

void ModbusServer::close_client(Client& c, const std::string& why, bool warning) {
    if (c.closed) return;
    ::close(c.fd);
    c.fd = -1;
    c.closed = true;
    note(warning, "client " + c.who + " closed: " + why);
}

}  // namespace leakd::daemon
