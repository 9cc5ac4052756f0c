#pragma once
// The supervisor thread of ARCHITECTURE.md: one epoll over the listening socket, the clients,
// a signalfd (SIGTERM/SIGINT: stop; SIGHUP: reopen files and re-read the config), a timerfd
// (the tick that drains the real-time loop's snapshots) and an eventfd (requests from other
// threads, for tests). It publishes events, answers commands, checks credentials, records,
// logs and talks to systemd. Nothing it does can stall the real-time loop: the two share
// only lock-free queues and atomics.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

#include "leakd/config/config.hpp"
#include "leakd/daemon/client_connection.hpp"
#include "leakd/daemon/event_publisher.hpp"
#include "leakd/daemon/logging.hpp"
#include "leakd/daemon/recorder.hpp"
#include "leakd/daemon/rt_loop.hpp"
#include "leakd/daemon/rt_thread.hpp"
#include "leakd/daemon/systemd_notifier.hpp"
#include "leakd/daemon/unix_listener.hpp"

namespace leakd::daemon {

/// What the command line overrides in the configuration (and keeps overriding on reload).
struct Overrides {
    std::optional<std::string> socket_path;
    std::optional<std::string> record_dir;
    std::vector<std::string> set;  ///< --set KEY=VALUE, applied by the loader on every load
};

/// Applies the command line's overrides to a configuration.
void apply_overrides(common::Config& config, const Overrides& o);

class Supervisor {
  public:
    Supervisor(common::Config config, Overrides overrides, RtLoop& loop, hal::Daq& daq,
               Recorder& recorder, Logging& logging, std::shared_ptr<LogTap> tap,
               SystemdNotifier& notifier, int control_fd);
    ~Supervisor();
    Supervisor(const Supervisor&) = delete;
    Supervisor& operator=(const Supervisor&) = delete;

    /// Binds the socket; throws std::runtime_error naming the path.
    void open_socket();
    /// The real-time thread, joined on shutdown.
    void attach(RtThread& thread) { rt_thread_ = &thread; }
    /// Serves until SIGTERM/SIGINT (or a stop request, or the end of a replay); then the
    /// outputs go safe, the recording is flushed and the socket removed. Returns the exit
    /// code (0, or 1 when a replay ended on a corrupt row).
    int run();

    [[nodiscard]] const std::string& socket_path() const { return config_.daemon.socket.path; }

    /// Requests through the control eventfd (any thread): the values written to it.
    static constexpr std::uint64_t request_stop = 1;
    static constexpr std::uint64_t request_reload = 1ull << 32;

  private:
    // nlohmann::json's moves are not noexcept, hence the check; a Pending is made and moved by
    // the supervisor only, never on the real-time path.
    struct Pending {  // NOLINT(bugprone-exception-escape)
        std::uint64_t client = 0;
        protocol::json id;
        std::string what;  ///< for the log: "valve V-1 open 100 % for 300 s"
        double duration_s = 0.0;
        bool capped = false;
        std::string valve;
        double open_percent = 0.0;
    };

    void tick();
    void drain_snapshots();
    void drain_results();
    void on_snapshot(const Snapshot& s);
    void accept_clients();
    void on_client(ClientConnection& c, std::uint32_t events);
    void handle_line(ClientConnection& c, const std::string& line);
    void handle_valve(ClientConnection& c, const protocol::json& id,
                      const protocol::ValveCommand& v);
    void handle_alarm_command(ClientConnection& c, const protocol::json& id, RtCommandKind kind);
    bool check_operator(ClientConnection& c, const protocol::json& id, std::string_view what);
    void send(ClientConnection& c, const protocol::json& message);
    void update_epoll(ClientConnection& c);
    void close_client(std::uint64_t id, const char* why);
    void reload();
    void reopen_daq();
    void shutdown();
    [[nodiscard]] double now_t_s() const;
    [[nodiscard]] std::string who(const ClientConnection& c) const;
    [[nodiscard]] protocol::json hello() const;

    common::Config config_;
    Overrides overrides_;
    RtLoop& loop_;
    hal::Daq& daq_;
    Recorder& recorder_;
    Logging& logging_;
    std::shared_ptr<LogTap> tap_;
    SystemdNotifier& notifier_;
    RtThread* rt_thread_ = nullptr;
    std::unique_ptr<UnixListener> listener_;
    EventPublisher publisher_;
    std::vector<std::string> valves_;  ///< output names, output order
    std::optional<gid_t> operator_gid_;

    int epoll_fd_ = -1, signal_fd_ = -1, timer_fd_ = -1, control_fd_ = -1;
    std::map<std::uint64_t, std::unique_ptr<ClientConnection>> clients_;
    std::uint64_t next_client_ = 1, clients_served_ = 0;
    std::map<std::uint64_t, Pending> pending_;
    std::uint64_t next_token_ = 1;

    Snapshot latest_{};
    bool have_latest_ = false;
    bool ready_sent_ = false;
    bool stopping_ = false;
    bool input_error_ = false;
    double start_wall_s_ = 0.0;
    double last_status_s_ = 0.0;
    std::uint64_t next_reopen_period_ = 0;  ///< the loop's period of the next reopen attempt
    std::uint64_t clients_refused_ = 0;
    double last_refusal_log_s_ = -1e300;
    std::string reported_recorder_error_;
    std::map<std::string, std::string> running_sections_;  ///< apply only at start
    std::vector<Event> events_;
};

}  // namespace leakd::daemon
