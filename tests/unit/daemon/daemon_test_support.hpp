#pragma once
// Fixtures of the daemon's tests: temporary directories, configurations edited from the
// prototype's, a daemon running in-process on the FakeDaq, and small socket clients.

#include <chrono>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <thread>
#include <unistd.h>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "fake_daq.hpp"
#include "leakd/config/config.hpp"
#include "leakd/daemon/daemon.hpp"
#include "leakd/protocol/protocol.hpp"

namespace leakd::test {

struct TempDir {
    std::filesystem::path path;
    TempDir() {
        std::string t = (std::filesystem::temp_directory_path() / "leakd-test-XXXXXX").string();
        path = ::mkdtemp(t.data());
        ::chmod(path.c_str(), 0755);  // other users (the credential tests) may enter
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    [[nodiscard]] std::string operator/(const std::string& name) const {
        return (path / name).string();
    }
};

inline std::string read_file(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// A configuration file in `dir`: `base` (relative to the source tree) edited by `edit`.
/// Relative paths of the base (the sim driver's scenario) are made absolute.
inline std::string write_config(const TempDir& dir, const std::function<void(YAML::Node&)>& edit,
                                const std::string& base = "config/prototype.yaml",
                                const std::string& name = "leakd.yaml") {
    const std::filesystem::path src = std::filesystem::path(LEAKD_SOURCE_DIR) / base;
    YAML::Node root = YAML::LoadFile(src.string());
    if (root["daq"] && root["daq"]["sim"] && root["daq"]["sim"]["scenario"]) {
        const auto s = root["daq"]["sim"]["scenario"].as<std::string>();
        root["daq"]["sim"]["scenario"] = (src.parent_path() / s).string();
    }
    root["daemon"]["valve_tests"]["allowed"] = true;
    root["daemon"]["socket"]["group"] = "";
    root["daemon"]["rt"]["lock_memory"] = false;  // tests share the machine
    edit(root);
    YAML::Emitter out;
    out << root;
    const std::string path = dir / name;
    std::ofstream(path) << out.c_str() << "\n";
    return path;
}

/// Connects to a Unix socket; -1 on failure.
inline int connect_unix(const std::string& path) {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
        ::close(fd);
        return -1;
    }
    return fd;
}

/// A line-oriented client with a timeout on every read.
class LineClient {
  public:
    explicit LineClient(const std::string& path) : fd_(connect_unix(path)) {}
    ~LineClient() {
        if (fd_ >= 0) ::close(fd_);
    }
    [[nodiscard]] bool connected() const { return fd_ >= 0; }
    void send(const std::string& s) { (void)::send(fd_, s.data(), s.size(), MSG_NOSIGNAL); }
    /// The next line, or "" after `timeout_s`, or "<closed>".
    std::string line(double timeout_s = 10.0) {
        const auto end =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
        for (;;) {
            if (auto nl = buf_.find('\n'); nl != std::string::npos) {
                std::string l = buf_.substr(0, nl);
                buf_.erase(0, nl + 1);
                return l;
            }
            if (std::chrono::steady_clock::now() > end) return "";
            timeval tv{0, 50'000};
            setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
            char b[65536];
            const ssize_t n = ::recv(fd_, b, sizeof b, 0);
            if (n == 0) return "<closed>";
            if (n > 0) buf_.append(b, static_cast<std::size_t>(n));
        }
    }
    /// The next message of `type`; others are kept for later calls. Null json on timeout.
    protocol::json next(const std::string& type, double timeout_s = 10.0) {
        for (auto it = backlog_.begin(); it != backlog_.end(); ++it) {
            if ((*it)["type"] == type) {
                protocol::json m = *it;
                backlog_.erase(it);
                return m;
            }
        }
        const auto end =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
        while (std::chrono::steady_clock::now() < end) {
            const std::string l = line(0.2);
            if (l == "<closed>") return {};
            if (l.empty()) continue;
            auto m = protocol::parse_message(l);
            if (!m) continue;
            if ((*m)["type"] == type) return *m;
            if (backlog_.size() < 10000 && (*m)["type"] != "estimate") backlog_.push_back(*m);
        }
        return {};
    }
    /// Sends a request and returns its reply.
    protocol::json request(const std::string& json_line, double timeout_s = 10.0) {
        send(json_line + "\n");
        return next("reply", timeout_s);
    }
    [[nodiscard]] int fd() const { return fd_; }

  private:
    int fd_;
    std::string buf_;
    std::deque<protocol::json> backlog_;
};

/// Hands the daemon a DAQ that the test owns, so that the test can look at it after the
/// daemon has ended (and destroyed what its factory gave it).
class BorrowedDaq final : public hal::Daq {
  public:
    explicit BorrowedDaq(hal::Daq& d) : d_(d) {}
    [[nodiscard]] std::string_view driver() const noexcept override { return d_.driver(); }
    void configure() override { d_.configure(); }
    void activate(const hal::OutputFrame& safe) override { d_.activate(safe); }
    void deactivate(const hal::OutputFrame& safe) noexcept override { d_.deactivate(safe); }
    hal::IoResult read(hal::InputFrame& in) noexcept override { return d_.read(in); }
    hal::IoResult write(const hal::OutputFrame& out) noexcept override { return d_.write(out); }
    bool reopen() override { return d_.reopen(); }
    [[nodiscard]] std::string last_error() const override { return d_.last_error(); }
    [[nodiscard]] std::string_view error_text() const noexcept override { return d_.error_text(); }
    [[nodiscard]] bool exhausted() const noexcept override { return d_.exhausted(); }

  private:
    hal::Daq& d_;
};

/// leakd in-process on a FakeDaq (or any DAQ the factory makes), in its own thread.
class RunningDaemon {
  public:
    RunningDaemon(daemon::DaemonOptions o, daemon::DaqFactory factory = {})
        : socket_(o.socket_path.value_or("")) {
        if (!factory)
            factory = [this](const common::Config& c) {
                owned_ = std::make_unique<FakeDaq>(c);
                fake = owned_.get();
                return std::make_unique<BorrowedDaq>(*owned_);
            };
        daemon_ = std::make_unique<daemon::Daemon>(std::move(o), std::move(factory));
        thread_ = std::thread([this] { exit_code_ = daemon_->run(); });
        // Ready once the socket answers.
        for (int i = 0; i < 400 && !up(); ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    ~RunningDaemon() { stop(); }
    bool up() const {
        const int fd = connect_unix(socket_);
        if (fd < 0) return false;
        ::close(fd);
        return true;
    }
    int stop() {
        if (thread_.joinable()) {
            daemon_->request_stop();
            thread_.join();
        }
        return exit_code_;
    }
    void reload() { daemon_->request_reload(); }
    FakeDaq* fake = nullptr;

  private:
    std::unique_ptr<FakeDaq> owned_;  ///< outlives the daemon's run
    std::string socket_;
    std::unique_ptr<daemon::Daemon> daemon_;
    std::thread thread_;
    int exit_code_ = -1;
};

/// Options for a daemon on `config` with its socket and recordings in `dir`.
inline daemon::DaemonOptions options(const TempDir& dir, const std::string& config,
                                     bool simulated = true, double time_scale = 1.0) {
    daemon::DaemonOptions o;
    o.config_path = config;
    o.socket_path = dir / "leakd.sock";
    o.record_dir = dir / "rec";
    o.simulated_clock = simulated;
    o.time_scale = time_scale;
    return o;
}

/// Polls `f` until it is true or `timeout_s` passed.
inline bool eventually(const std::function<bool()>& f, double timeout_s = 20.0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
        if (f()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return f();
}

}  // namespace leakd::test
