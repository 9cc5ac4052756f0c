#include "entry_points.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <unistd.h>
#include <variant>

#include <leakd/config/config.hpp>
#include <leakd/config/config_error.hpp>
#include <leakd/core/engine.hpp>
#include <leakd/daemon/client_connection.hpp>
#include <leakd/protocol/protocol.hpp>
#include <leakd/recording/recording_reader.hpp>
#include <leakd/scenario/scenario.hpp>

namespace leakd::fuzz {
namespace {

namespace protocol = leakd::protocol;

[[noreturn]] void broken(const std::string& what) {
    throw InvariantBroken(what);
}

[[noreturn]] void system_failed(const char* what) {
    // Not the input's fault: the harness cannot run, which must not pass for a clean run.
    throw std::runtime_error(std::string("fuzz harness: ") + what + ": " + std::strerror(errno));
}

/// The input as a file the loaders can open by path, in memory (no disk, nothing left behind).
class MemFile {
  public:
    explicit MemFile(std::string_view content) : fd_(::memfd_create("leakd-fuzz", MFD_CLOEXEC)) {
        if (fd_ < 0) system_failed("memfd_create");
        std::size_t done = 0;
        while (done < content.size()) {
            const ssize_t n = ::write(fd_, content.data() + done, content.size() - done);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) system_failed("write to the memfd");
            done += static_cast<std::size_t>(n);
        }
    }
    ~MemFile() { ::close(fd_); }
    MemFile(const MemFile&) = delete;
    MemFile& operator=(const MemFile&) = delete;

    [[nodiscard]] std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

  private:
    int fd_;
};

const common::Config& simulation_config() {
    // Loaded once: the scenario target fuzzes the scenario, not this file.
    static const common::Config config =
        common::load_config(LEAKD_SOURCE_DIR "/config/prototype-sim.yaml");
    return config;
}

/// leakd and leaksim build the detector from every configuration the loader accepts, so that
/// must work too (no exception, no undefined behaviour, no absurd allocation).
void build_engine(const common::Config& config) {
    const core::Engine engine(config.engine);
    (void)engine;
}

// ---- protocol ------------------------------------------------------------------------------

/// A message leakd sends: one JSON object with a string `type`, on one line.
void check_message_line(const std::string& line, std::string_view type) {
    if (line.empty() || line.back() != '\n') broken("a message does not end with a newline");
    const std::string_view body(line.data(), line.size() - 1);
    if (body.find('\n') != std::string_view::npos) broken("a message spans two lines");
    const auto m = protocol::parse_message(body);
    if (!m) broken("leakd's own message does not parse: " + std::string(body.substr(0, 200)));
    if ((*m)["type"] != type) broken("a message of type " + (*m)["type"].dump());
}

void check_command(const protocol::Command& command) {
    if (const auto* s = std::get_if<protocol::SubscribeCommand>(&command)) {
        if ((s->topics & ~protocol::all_topics) != 0) broken("subscribe to unknown topic bits");
        if (s->decimation < 0 || s->decimation > 100'000'000) broken("decimation out of range");
    } else if (const auto* u = std::get_if<protocol::UnsubscribeCommand>(&command)) {
        if ((u->topics & ~protocol::all_topics) != 0) broken("unsubscribe unknown topic bits");
    } else if (const auto* v = std::get_if<protocol::ValveCommand>(&command)) {
        if (!(v->open_percent >= 0.0 && v->open_percent <= 100.0))
            broken("open_percent outside [0, 100]");
        if (v->duration_s && !(std::isfinite(*v->duration_s) && *v->duration_s > 0.0))
            broken("a duration that is not positive and finite");
    }
}

bool same_command(const protocol::Command& a, const protocol::Command& b) {
    if (a.index() != b.index()) return false;
    if (const auto* s = std::get_if<protocol::StatusCommand>(&a))
        return s->histogram == std::get<protocol::StatusCommand>(b).histogram;
    if (const auto* s = std::get_if<protocol::SubscribeCommand>(&a)) {
        const auto& t = std::get<protocol::SubscribeCommand>(b);
        return s->topics == t.topics && s->decimation == t.decimation;
    }
    if (const auto* u = std::get_if<protocol::UnsubscribeCommand>(&a))
        return u->topics == std::get<protocol::UnsubscribeCommand>(b).topics;
    if (const auto* v = std::get_if<protocol::ValveCommand>(&a)) {
        const auto& w = std::get<protocol::ValveCommand>(b);
        return v->valve == w.valve && v->open_percent == w.open_percent &&
               v->duration_s == w.duration_s;
    }
    return true;  // ack and rearm carry nothing
}

// ---- the daemon's framing ------------------------------------------------------------------

/// What the framing must make of the whole stream, however it arrives: every line that ends
/// with a newline and is within the limit (a '\r' before the newline removed, empty lines
/// skipped), and one "too long" per line beyond the limit, the unterminated last one included.
struct Framed {
    std::vector<std::string> lines;
    std::size_t overlong = 0;
};

Framed reference_framing(std::string_view stream, std::size_t max_line) {
    Framed f;
    std::size_t start = 0;
    while (start < stream.size()) {
        const std::size_t nl = stream.find('\n', start);
        const std::size_t end = nl == std::string_view::npos ? stream.size() : nl;
        std::string_view line = stream.substr(start, end - start);
        if (line.size() > max_line) {
            ++f.overlong;
        } else if (nl != std::string_view::npos) {
            if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
            if (!line.empty()) f.lines.emplace_back(line);
        }
        if (nl == std::string_view::npos) break;
        start = nl + 1;
    }
    return f;
}

class SocketPair {
  public:
    SocketPair() {
        if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fd_) != 0)
            system_failed("socketpair");
    }
    ~SocketPair() {
        for (int fd : fd_)
            if (fd >= 0) ::close(fd);
    }
    SocketPair(const SocketPair&) = delete;
    SocketPair& operator=(const SocketPair&) = delete;

    /// The daemon's end, given to a ClientConnection (which closes it).
    int release_daemon_end() {
        const int fd = fd_[0];
        fd_[0] = -1;
        return fd;
    }
    [[nodiscard]] int client() const { return fd_[1]; }

  private:
    int fd_[2];
};

std::uint32_t next_random(std::uint32_t& state) {
    // xorshift32: the piece sizes only need to vary, reproducibly from the input.
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return state;
}

/// 1 B to 64 KiB, small sizes as likely as large ones (a byte at a time, then a burst).
std::size_t piece_size(std::uint32_t& state) {
    const std::uint32_t r = next_random(state);
    const unsigned bits = (r >> 27) % 17;
    return 1 + (r & ((1u << bits) - 1));
}

void send_all(int fd, std::string_view data) {
    std::size_t done = 0;
    while (done < data.size()) {
        const ssize_t n = ::send(fd, data.data() + done, data.size() - done, MSG_NOSIGNAL);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) system_failed("send to the socket pair");
        done += static_cast<std::size_t>(n);
    }
}

std::size_t pending(int fd) {
    int n = 0;
    if (::ioctl(fd, FIONREAD, &n) != 0) system_failed("ioctl FIONREAD");
    return static_cast<std::size_t>(n);
}

}  // namespace

Outcome config(std::string_view data) {
    try {
        build_engine(common::parse_config(std::string(data), "fuzz.yaml"));
        return Outcome::accepted;
    } catch (const common::ConfigError&) {
        return Outcome::rejected;
    }
}

Outcome config_overrides(std::string_view data) {
    std::vector<std::string> overrides;
    std::string_view text = data;
    if (const std::size_t nul = data.find('\0'); nul != std::string_view::npos) {
        const std::string_view list = data.substr(0, nul);
        text = data.substr(nul + 1);
        std::size_t start = 0;
        while (start <= list.size()) {
            const std::size_t nl = std::min(list.find('\n', start), list.size());
            if (nl > start) overrides.emplace_back(list.substr(start, nl - start));
            start = nl + 1;
        }
    }
    const MemFile file(text);
    try {
        build_engine(common::load_config(file.path(), overrides));
        return Outcome::accepted;
    } catch (const common::ConfigError&) {
        return Outcome::rejected;
    }
}

Outcome scenario(std::string_view data) {
    const common::Config& config = simulation_config();
    try {
        (void)common::parse_scenario(std::string(data), "fuzz-scenario.yaml", config);
        return Outcome::accepted;
    } catch (const common::ConfigError&) {
        return Outcome::rejected;
    }
}

Outcome recording(std::string_view data) {
    double period_s = 0.118;
    std::string_view csv = data;
    if (const std::size_t nl = data.find('\n'); nl != std::string_view::npos) {
        const std::string_view first = data.substr(0, nl);
        double v = 0.0;
        const auto [ptr, ec] = std::from_chars(first.data(), first.data() + first.size(), v);
        if (!first.empty() && ec == std::errc() && ptr == first.data() + first.size()) {
            period_s = v;
            csv = data.substr(nl + 1);
        }
    }
    const MemFile file(csv);
    try {
        common::RecordingReader reader(file.path(), period_s);
        if (!(std::isfinite(reader.period_s()) && reader.period_s() > 0.0))
            broken("a period that is not positive and finite");
        common::RecordingRow row;
        std::size_t rows = 0, last_line = 0;
        double last_t = 0.0;
        while (reader.next(row)) {
            for (double v : {row.t_s, row.q_in_m3s, row.q_out_m3s, row.h_in_m, row.h_out_m})
                if (!std::isfinite(v)) broken("a row with a value that is not finite");
            if (rows > 0 && !(row.t_s > last_t)) broken("time does not increase");
            if (row.line <= last_line) broken("line numbers do not increase");
            last_t = row.t_s;
            last_line = row.line;
            if (reader.rows() != ++rows) broken("rows() miscounts");
        }
        return Outcome::accepted;
    } catch (const common::RecordingError&) {
        return Outcome::rejected;
    }
}

Outcome request(std::string_view line) {
    auto parsed = protocol::parse_request(line);
    // The supervisor answers every line; serialising the reply must work for whatever the
    // client sent (its id is echoed).
    if (const auto* err = std::get_if<protocol::RequestError>(&parsed)) {
        check_message_line(
            protocol::encode_message(protocol::reply_error(err->id, err->message), 1, 0.0),
            "reply");
        return Outcome::rejected;
    }
    const auto& req = std::get<protocol::Request>(parsed);
    check_message_line(protocol::encode_message(protocol::reply_ok(req.id), 1, 0.0), "reply");
    check_command(req.command);
    // What leakctl sends for this command reads back as the same command and id.
    std::string again = protocol::encode_request(req.id, req.command);
    if (again.empty() || again.back() != '\n') broken("encode_request gives no line");
    again.pop_back();
    const auto reparsed = protocol::parse_request(again);
    const auto* back = std::get_if<protocol::Request>(&reparsed);
    if (!back) broken("the re-encoded request is refused: " + again);
    if (back->id != req.id || !same_command(back->command, req.command))
        broken("the re-encoded request differs: " + again);
    return Outcome::accepted;
}

Outcome request_stream(std::string_view data) {
    if (data.size() < 5) return Outcome::rejected;
    const std::size_t max_line = std::size_t{256} << (static_cast<unsigned char>(data[0]) % 9);
    std::uint32_t state = 0;
    for (std::size_t i = 1; i < 5; ++i)
        state = (state << 8) | static_cast<unsigned char>(data[i]);
    if (state == 0) state = 0x9e3779b9u;  // xorshift stays at 0 from 0
    const std::string_view stream = data.substr(5);

    // Read with the supervisor's budget per wake-up, until the socket holds nothing.
    constexpr std::size_t read_budget = 256 * 1024;
    SocketPair pair;
    daemon::ClientConnection connection(pair.release_daemon_end(), 16, {}, max_line, 1024);
    Framed got;
    std::vector<daemon::ClientConnection::Overlong> overlong;
    auto drain = [&] {
        while (pending(connection.fd()) > 0)
            if (connection.read_available(read_budget, got.lines, overlong) !=
                daemon::ClientConnection::ReadStatus::open)
                broken("the connection reads as closed while the client is connected");
    };
    for (std::size_t at = 0; at < stream.size();) {
        const std::size_t n = std::min(piece_size(state), stream.size() - at);
        send_all(pair.client(), stream.substr(at, n));
        at += n;
        drain();
    }
    if (::shutdown(pair.client(), SHUT_WR) != 0) system_failed("shutdown");
    if (connection.read_available(read_budget, got.lines, overlong) !=
        daemon::ClientConnection::ReadStatus::closed)
        broken("the client's end of stream is not seen");
    got.overlong = overlong.size();

    const Framed want = reference_framing(stream, max_line);
    if (got.lines != want.lines)
        broken(
            "the framing depends on how the stream is split: " + std::to_string(got.lines.size()) +
            " lines, " + std::to_string(want.lines.size()) + " expected");
    if (got.overlong != want.overlong)
        broken(std::to_string(got.overlong) + " lines too long, " + std::to_string(want.overlong) +
               " expected");
    bool all_accepted = !got.lines.empty();
    for (const std::string& line : got.lines)
        all_accepted = request(line) == Outcome::accepted && all_accepted;
    return all_accepted ? Outcome::accepted : Outcome::rejected;
}

const std::vector<Target>& targets() {
    static const std::vector<Target> all = {
        {"config", config},     {"config_overrides", config_overrides},
        {"scenario", scenario}, {"recording", recording},
        {"request", request},   {"request_stream", request_stream},
    };
    return all;
}

}  // namespace leakd::fuzz
