#pragma once
// leakd as a child process for the HIL tests: a temporary directory, a shell command runner,
// the daemon forked and exec'ed with its stderr in a log file, and a socket client that reads
// leakd's newline-delimited JSON. The binaries are run, not linked: the tests see what a user
// sees.

#include <functional>
#include <string>
#include <sys/types.h>
#include <vector>

#include <nlohmann/json.hpp>

namespace leakd::hil {

using json = nlohmann::json;

inline const std::string source_dir = LEAKD_SOURCE_DIR;

struct TempDir {
    std::string path;
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    [[nodiscard]] std::string operator/(const std::string& n) const { return path + "/" + n; }
};

struct Result {
    int code = -1;
    std::string out;
};

/// Runs a command line (through the shell), capturing stdout and stderr.
Result sh(const std::string& cmd);

/// The whole file as a string ("" when it cannot be read).
std::string read_text(const std::string& path);

/// The JSON objects among the lines of `out` (e.g. a `watch --json` output).
std::vector<json> messages(const std::string& out);

/// The leakd command line: `--config`, `--scenario`, `--socket`, `--record-dir` and
/// `--simulated-clock` (unless `extra` has `--time-scale`), then `extra`.
struct LeakdArgs {
    std::string config = source_dir + "/config/prototype-sim.yaml";
    std::string scenario{};  ///< a path, or a name in config/scenarios; empty: the config's
    bool simulated_clock = true;
    std::vector<std::string> extra{};  ///< e.g. {"--set", "daq.failures.max_consecutive=5"}
    /// Runs in the child between fork and exec (e.g. setrlimit); async-signal-safe only.
    std::function<void()> in_child{};
};

/// leakd in a child process, its stderr in `log`; killed (SIGKILL) when destroyed.
class Leakd {
  public:
    Leakd(const TempDir& dir, LeakdArgs args);
    Leakd(const TempDir& dir, const std::string& scenario);
    ~Leakd();
    Leakd(const Leakd&) = delete;
    Leakd& operator=(const Leakd&) = delete;

    /// True once the socket exists (waits at most `timeout_s`).
    bool wait_for_socket(double timeout_s = 10.0) const;
    /// SIGTERM and the exit code (-1 if it did not exit within `timeout_s`).
    int terminate(double timeout_s = 20.0);
    /// Sends `sig`, then waits for the exit (as terminate); for SIGKILL the code is 128 + 9.
    int signal_and_wait(int sig, double timeout_s = 20.0);
    /// leakctl against this leakd.
    [[nodiscard]] Result ctl(const std::string& args) const;
    /// `leakctl status --json`, parsed (a null json when it fails).
    [[nodiscard]] json status() const;
    /// Waits (at most `timeout_s` of wall time) until the plant time (`status` t_s) reaches
    /// `t_s`. On the simulated clock the plant's pace against the wall's depends on the build
    /// and the machine's load: a test that must act at a plant time waits for it.
    bool wait_plant_time(double t_s, double timeout_s = 120.0) const;
    [[nodiscard]] pid_t pid() const { return pid_; }

    std::string socket, log, record_dir;

  private:
    pid_t pid_ = -1;
};

/// A client of leakd's socket: the hello on connect, one command at a time, events as they come.
class Client {
  public:
    explicit Client(const std::string& socket_path);
    ~Client();
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;
    [[nodiscard]] bool connected() const { return fd_ >= 0; }
    /// Sends `cmd` (an id is added) and returns its reply; the events read meanwhile are
    /// kept (events()). A null json on timeout or a closed connection.
    json request(json cmd, double timeout_s = 10.0);
    /// The next message, or a null json after `timeout_s` (or when the connection closed).
    json next(double timeout_s);
    /// Reads messages until `stop` returns true for one (true) or the time runs out (false);
    /// every message read is appended to events().
    bool read_until(const std::function<bool(const json&)>& stop, double timeout_s);
    [[nodiscard]] const std::vector<json>& events() const { return events_; }
    [[nodiscard]] const json& hello() const { return hello_; }

  private:
    int fd_ = -1;
    std::string buffer_;
    std::vector<json> events_;
    json hello_;
    int next_id_ = 1;
};

/// Polls `cond` every 20 ms until it holds (true) or `timeout_s` of wall time has passed (its
/// last value).
bool wait_for(const std::function<bool()>& cond, double timeout_s);

/// The port leakd's Modbus server logged ("modbus: listening on 127.0.0.1 port N"), 0 if none
/// within 10 s.
int logged_modbus_port(const Leakd& d);

/// The recording files of a directory (leakd-*.csv), sorted by name.
std::vector<std::string> recordings(const std::string& dir);

/// The complete lines (ending with a newline) of a file, and whether a partial one follows.
struct Lines {
    std::vector<std::string> lines;
    bool partial_tail = false;
};
Lines read_lines(const std::string& path);

}  // namespace leakd::hil
