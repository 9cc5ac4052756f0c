#pragma once
// The supervisor thread (docs/architecture.md "Threads"): it puts together an event loop
// (epoll, signals, the tick, a control eventfd), the client hub (the socket's clients), the
// command desk (the clients' commands to the real-time loop) and the snapshot sinks (the
// recording, the socket's events, the journal, systemd; registered in one list in the
// constructor), and owns reload, the DAQ's reopening and the shutdown. Nothing it does can
// stall the real-time loop: the two share only lock-free queues and atomics.
//
// SIGTERM/SIGINT: stop; SIGHUP: reopen files and re-read the configuration; the eventfd
// carries the same requests from other threads (tests).

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "leakd/config/config.hpp"
#include "leakd/daemon/client_hub.hpp"
#include "leakd/daemon/command_desk.hpp"
#include "leakd/daemon/event_loop.hpp"
#include "leakd/daemon/logging.hpp"
#include "leakd/daemon/recorder.hpp"
#include "leakd/daemon/rt_loop.hpp"
#include "leakd/daemon/rt_thread.hpp"
#include "leakd/daemon/snapshot_sink.hpp"
#include "leakd/daemon/systemd_notifier.hpp"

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
    /// `control_fd`: an eventfd of requests (request_stop, request_reload), or -1.
    Supervisor(common::Config config, Overrides overrides, RtLoop& loop, hal::Daq& daq,
               Logging& logging, int control_fd);
    ~Supervisor();
    Supervisor(const Supervisor&) = delete;
    Supervisor& operator=(const Supervisor&) = delete;

    /// Opens the recording and binds the socket; throws std::runtime_error naming the path.
    void open();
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
    void tick();
    void drain_snapshots();
    void on_snapshot(const Snapshot& s);
    void reload();
    void reopen_daq();
    void shutdown();
    [[nodiscard]] protocol::json hello() const;
    [[nodiscard]] protocol::json status(bool histograms);

    common::Config config_;
    Overrides overrides_;
    RtLoop& loop_;
    hal::Daq& daq_;
    Logging& logging_;
    int control_fd_;
    std::vector<std::string> valves_;  ///< output names, output order
    Recorder recorder_;
    SystemdNotifier notifier_;
    RtThread* rt_thread_ = nullptr;

    EventLoop events_;
    ClientHub hub_;
    CommandDesk desk_;
    std::vector<std::unique_ptr<SnapshotSink>> sinks_;  ///< every snapshot, in this order

    Snapshot latest_{};
    bool have_latest_ = false;
    bool input_error_ = false;
    double start_wall_s_ = 0.0;
    std::uint64_t next_reopen_period_ = 0;  ///< the loop's period of the next reopen attempt
    std::map<std::string, std::string> running_sections_;  ///< apply only at start
};

}  // namespace leakd::daemon
