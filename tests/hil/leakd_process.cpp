#include "leakd_process.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <poll.h>
#include <regex>
#include <signal.h>
#include <sstream>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "unix_connect.hpp"

namespace leakd::hil {

namespace {

using clock_type = std::chrono::steady_clock;

clock_type::time_point after(double s) {
    return clock_type::now() +
           std::chrono::duration_cast<clock_type::duration>(std::chrono::duration<double>(s));
}

}  // namespace

TempDir::TempDir() {
    std::string t = (std::filesystem::temp_directory_path() / "leakd-hil-XXXXXX").string();
    path = ::mkdtemp(t.data());
}

TempDir::~TempDir() {
    std::error_code ec;
    // A test may have left a directory without write permission.
    for (const auto& e : std::filesystem::recursive_directory_iterator(path, ec))
        if (e.is_directory(ec))
            std::filesystem::permissions(e.path(), std::filesystem::perms::owner_all,
                                         std::filesystem::perm_options::add, ec);
    std::filesystem::remove_all(path, ec);
}

Result sh(const std::string& cmd) {
    Result r;
    FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
    if (!p) return r;
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0)
        r.out.append(buf, n);
    const int st = ::pclose(p);
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<json> messages(const std::string& out) {
    std::vector<json> v;
    std::istringstream in(out);
    std::string line;
    while (std::getline(in, line)) {
        json j = json::parse(line, nullptr, false);
        if (j.is_object()) v.push_back(j);
    }
    return v;
}

Leakd::Leakd(const TempDir& dir, const std::string& scenario)
    : Leakd(dir, LeakdArgs{.scenario = scenario}) {}

Leakd::Leakd(const TempDir& dir, LeakdArgs a) {
    socket = dir / "leakd.sock";
    log = dir / "leakd.log";
    record_dir = dir / "rec";
    std::vector<std::string> args{LEAKD_BIN, "--config", a.config};
    if (!a.scenario.empty()) {
        const std::string sc = a.scenario.find('/') == std::string::npos
                                   ? source_dir + "/config/scenarios/" + a.scenario
                                   : a.scenario;
        args.insert(args.end(), {"--scenario", sc});
    }
    args.insert(args.end(), {"--socket", socket, "--record-dir", record_dir});
    if (a.simulated_clock) args.emplace_back("--simulated-clock");
    args.insert(args.end(), a.extra.begin(), a.extra.end());
    std::vector<char*> argv;
    for (auto& s : args)
        argv.push_back(s.data());
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ == 0) {
        if (!std::freopen(log.c_str(), "w", stderr)) std::_Exit(126);
        if (a.in_child) a.in_child();
        ::execv(LEAKD_BIN, argv.data());
        std::_Exit(127);
    }
    (void)wait_for_socket();
}

Leakd::~Leakd() {
    if (pid_ > 0) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
    }
}

bool Leakd::wait_for_socket(double timeout_s) const {
    const auto end = after(timeout_s);
    while (clock_type::now() < end) {
        if (std::filesystem::exists(socket)) return true;
        if (pid_ <= 0 || ::waitpid(pid_, nullptr, WNOHANG) != 0) return false;  // it ended
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
}

int Leakd::terminate(double timeout_s) {
    return signal_and_wait(SIGTERM, timeout_s);
}

int Leakd::signal_and_wait(int sig, double timeout_s) {
    if (pid_ <= 0) return -1;
    ::kill(pid_, sig);
    const auto end = after(timeout_s);
    while (clock_type::now() < end) {
        int st = 0;
        if (::waitpid(pid_, &st, WNOHANG) == pid_) {
            pid_ = -1;
            return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
}

Result Leakd::ctl(const std::string& args) const {
    return sh(std::string(LEAKCTL_BIN) + " --socket " + socket + " " + args);
}

json Leakd::status() const {
    const Result r = ctl("status --json");
    if (r.code != 0) return nullptr;
    json j = json::parse(r.out, nullptr, false);
    return j.is_discarded() ? json(nullptr) : j;
}

bool wait_for(const std::function<bool()>& cond, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(timeout_s));
    while (std::chrono::steady_clock::now() < end) {
        if (cond()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return cond();
}

bool Leakd::wait_plant_time(double t_s, double timeout_s) const {
    return wait_for(
        [&] {
            const json st = status();
            return st.is_object() && st.contains("t_s") && st["t_s"].is_number() &&
                   st["t_s"].get<double>() >= t_s;
        },
        timeout_s);
}

Client::Client(const std::string& socket_path) {
    fd_ = connect_unix(socket_path);
    if (fd_ < 0) return;
    hello_ = next(10.0);
}

Client::~Client() {
    if (fd_ >= 0) ::close(fd_);
}

json Client::next(double timeout_s) {
    const auto end = after(timeout_s);
    while (fd_ >= 0) {
        if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
            json j = json::parse(buffer_.substr(0, nl), nullptr, false);
            buffer_.erase(0, nl + 1);
            if (j.is_object()) return j;
            continue;
        }
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(end - clock_type::now()).count();
        if (left <= 0) return nullptr;
        pollfd p{fd_, POLLIN, 0};
        if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
        char buf[65536];
        const ssize_t n = ::read(fd_, buf, sizeof buf);
        if (n <= 0) {
            ::close(fd_);
            fd_ = -1;
            return nullptr;
        }
        buffer_.append(buf, static_cast<std::size_t>(n));
    }
    return nullptr;
}

json Client::request(json cmd, double timeout_s) {
    if (fd_ < 0) return nullptr;
    const int id = next_id_++;
    cmd["id"] = id;
    const std::string line = cmd.dump() + "\n";
    if (::send(fd_, line.data(), line.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(line.size()))
        return nullptr;
    const auto end = after(timeout_s);
    while (clock_type::now() < end) {
        const double left = std::chrono::duration<double>(end - clock_type::now()).count();
        json m = next(left);
        if (m.is_null()) return nullptr;
        if (m.value("type", "") == "reply" && m.value("id", json()) == id) return m;
        events_.push_back(std::move(m));
    }
    return nullptr;
}

bool Client::read_until(const std::function<bool(const json&)>& stop, double timeout_s) {
    const auto end = after(timeout_s);
    while (clock_type::now() < end) {
        const double left = std::chrono::duration<double>(end - clock_type::now()).count();
        json m = next(left);
        if (m.is_null()) return false;
        events_.push_back(m);
        if (stop(m)) return true;
    }
    return false;
}

std::vector<std::string> recordings(const std::string& dir) {
    std::vector<std::string> v;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name.starts_with("leakd-") && name.ends_with(".csv")) v.push_back(e.path().string());
    }
    std::sort(v.begin(), v.end());
    return v;
}

Lines read_lines(const std::string& path) {
    Lines l;
    const std::string text = read_text(path);
    std::size_t from = 0;
    for (std::size_t nl; (nl = text.find('\n', from)) != std::string::npos; from = nl + 1)
        l.lines.push_back(text.substr(from, nl - from));
    l.partial_tail = from < text.size();
    return l;
}

int logged_modbus_port(const Leakd& d) {
    const std::regex re("modbus: listening on \\S+ port ([0-9]+)");
    for (int i = 0; i < 400; ++i) {
        std::smatch m;
        const std::string log = read_text(d.log);
        if (std::regex_search(log, m, re)) return std::stoi(m[1]);
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    return 0;
}

}  // namespace leakd::hil
