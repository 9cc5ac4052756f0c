#pragma once
// leakd's log: spdlog to journald when systemd started it with its stderr on the journal
// (JOURNAL_STREAM names stderr's device and inode), else to stderr; optionally also to a
// file (reopened on SIGHUP, for logrotate); and a copy of every message for the socket's
// `log` topic. Only the supervisor logs: the real-time loop never does.

#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <spdlog/logger.h>

#include "leakd/config/daemon_config.hpp"

namespace leakd::daemon {

struct LogLine {
    std::string level;
    std::string message;
};

/// The messages logged since the last take(), bounded (the oldest are dropped).
class LogTap {
  public:
    explicit LogTap(std::size_t capacity = 1000) : capacity_(capacity) {}
    void push(LogLine line);
    std::vector<LogLine> take();

  private:
    std::mutex mutex_;  // spdlog may log from any thread; never the real-time one
    std::deque<LogLine> lines_;
    std::size_t capacity_;
};

class Logging {
  public:
    /// Installs the default logger "leakd".
    Logging(const common::DaemonConfig& config, std::shared_ptr<LogTap> tap);
    /// Reopens the log file (SIGHUP) and applies a new level and file name (a reload).
    void reopen(const common::DaemonConfig& config);
    [[nodiscard]] bool journald() const { return journald_; }
    /// The copy of every message for the socket's `log` topic (may be null).
    [[nodiscard]] const std::shared_ptr<LogTap>& tap() const { return tap_; }

  private:
    void build(const common::DaemonConfig& config);
    std::shared_ptr<LogTap> tap_;
    bool journald_ = false;
};

/// True when stderr is the journal stream systemd gave us.
bool stderr_is_journal();

}  // namespace leakd::daemon
