#pragma once
// The `daemon:` and `recording:` sections: how leakd runs (socket, permissions, real-time
// thread, client limits) and where it records. Loaded by src/config/src/daemon_config.cpp.
// Both sections are optional; every key has the default written here (docs/operations.md).

#include <cstdint>
#include <string>
#include <vector>

namespace leakd::common {

/// The Unix socket of docs/protocol.md.
struct SocketConfig {
    std::string path = "/run/leakd/leakd.sock";
    std::uint32_t mode = 0660;  ///< file mode of the socket (YAML: an octal string, "0660")
    std::string group;          ///< group that owns the socket; empty: the daemon's own group
};

/// Valve test commands from the socket.
struct ValveTestConfig {
    bool allowed = false;               ///< refused unless the site says so
    double max_duration_s = 900.0;      ///< a command's duration is capped at this
    double default_duration_s = 300.0;  ///< when a command gives none
};

/// The real-time thread (docs/architecture.md "Threads").
struct RtConfig {
    int priority = 80;        ///< SCHED_FIFO priority, 1..99
    bool required = false;    ///< refuse to start without SCHED_FIFO and locked memory
    std::vector<int> cpus;    ///< CPU affinity; empty: any CPU
    bool lock_memory = true;  ///< mlockall(MCL_CURRENT | MCL_FUTURE)
    std::int64_t stack_prefault_bytes =
        std::int64_t{256} * 1024;  ///< stack touched before the first cycle
    /// Consecutive missed deadlines after which the outputs go to their safe values.
    int max_consecutive_misses = 5;
    int histogram_bins = 10000;  ///< 1 µs bins of the latency histograms (cyclictest's -h)
};

/// Socket clients.
struct ClientLimits {
    int max_clients = 128;
    std::int64_t max_line_bytes =
        std::int64_t{64} * 1024;  ///< docs/protocol.md "Framing": at most 64 KiB per line
    int queue_messages = 1024;    ///< per-client outgoing queue; beyond: dropped
    int socket_buffer_bytes = 0;  ///< SO_SNDBUF of each client's socket; 0: the kernel's default
};

struct DaemonConfig {
    SocketConfig socket;
    std::string operator_group = "leakd-operators";  ///< may send valve commands (and root)
    ValveTestConfig valve_tests;
    RtConfig rt;
    ClientLimits clients;
    int estimate_decimation = 1;   ///< default for `subscribe` without a decimation
    double status_period_s = 5.0;  ///< how often STATUS= is sent to systemd
    std::string log_file;          ///< empty: journald under systemd, else stderr
    std::string log_level = "info";
    /// One flock(2)ed file per DAQ channel in use: two instances never share a channel
    /// (docs/fleet.md "Instances").
    std::string lock_dir = "/run/lock/leakd";
};

/// The per-cycle CSV recording (a superset of the contract of docs/recording.md).
struct RecordingConfig {
    bool enabled = true;
    std::string dir = "/var/lib/leakd/recordings";
    std::int64_t max_file_bytes = 256LL * 1024 * 1024;  ///< rotate beyond this size
    double max_file_age_s = 86400.0;                    ///< rotate after this wall time
    double flush_period_s = 1.0;                        ///< a crash loses at most this much
    int max_files = 0;  ///< oldest recordings deleted beyond this count; 0 keeps all
};

}  // namespace leakd::common
