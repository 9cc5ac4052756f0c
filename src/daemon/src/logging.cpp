#include "leakd/daemon/logging.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sys/stat.h>

#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/sinks/systemd_sink.h>
#include <spdlog/spdlog.h>

namespace leakd::daemon {
namespace {

/// Copies every message into the tap (the socket's log topic).
class TapSink final : public spdlog::sinks::base_sink<std::mutex> {
  public:
    explicit TapSink(std::shared_ptr<LogTap> tap) : tap_(std::move(tap)) {}

  protected:
    void sink_it_(const spdlog::details::log_msg& msg) override {
        const auto level = spdlog::level::to_string_view(msg.level);
        tap_->push({std::string(level.data(), level.size()),
                    std::string(msg.payload.data(), msg.payload.size())});
    }
    void flush_() override {}

  private:
    std::shared_ptr<LogTap> tap_;
};

}  // namespace

void LogTap::push(LogLine line) {
    std::lock_guard lock(mutex_);
    if (lines_.size() >= capacity_) lines_.pop_front();
    lines_.push_back(std::move(line));
}

std::vector<LogLine> LogTap::take() {
    std::lock_guard lock(mutex_);
    std::vector<LogLine> out(std::make_move_iterator(lines_.begin()),
                             std::make_move_iterator(lines_.end()));
    lines_.clear();
    return out;
}

bool stderr_is_journal() {
    const char* js = std::getenv("JOURNAL_STREAM");
    if (!js) return false;
    // JOURNAL_STREAM is "device:inode" (systemd.exec(5)).
    char* end = nullptr;
    errno = 0;
    const unsigned long long dev = std::strtoull(js, &end, 10);
    if (errno != 0 || end == js || *end != ':') return false;
    const char* rest = end + 1;
    const unsigned long long ino = std::strtoull(rest, &end, 10);
    if (errno != 0 || end == rest || *end != '\0') return false;
    struct stat st {};
    if (fstat(2, &st) != 0) return false;
    return static_cast<unsigned long long>(st.st_dev) == dev &&
           static_cast<unsigned long long>(st.st_ino) == ino;
}

Logging::Logging(const common::DaemonConfig& config, std::shared_ptr<LogTap> tap)
    : tap_(std::move(tap)) {
    build(config);
}

void Logging::reopen(const common::DaemonConfig& config) {
    build(config);
}

void Logging::build(const common::DaemonConfig& config) {
    std::vector<spdlog::sink_ptr> sinks;
    journald_ = stderr_is_journal();
    if (journald_)
        sinks.push_back(std::make_shared<spdlog::sinks::systemd_sink_mt>("leakd"));
    else
        sinks.push_back(std::make_shared<spdlog::sinks::stderr_sink_mt>());
    std::string file_problem;
    if (!config.log_file.empty()) {
        try {
            sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(config.log_file));
        } catch (const spdlog::spdlog_ex& e) {
            file_problem = e.what();
        }
    }
    if (tap_) sinks.push_back(std::make_shared<TapSink>(tap_));
    auto logger = std::make_shared<spdlog::logger>("leakd", sinks.begin(), sinks.end());
    logger->set_level(spdlog::level::from_str(config.log_level));
    // journald stamps each message itself; stderr and the file get a time and level.
    if (journald_)
        sinks.front()->set_pattern("%v");
    else
        sinks.front()->set_pattern("%Y-%m-%d %H:%M:%S.%e %l: %v");
    if (sinks.size() > 1 && !config.log_file.empty() && file_problem.empty())
        sinks[1]->set_pattern("%Y-%m-%d %H:%M:%S.%e %l: %v");
    logger->flush_on(spdlog::level::info);
    spdlog::set_default_logger(logger);
    if (!file_problem.empty())
        spdlog::error("log file {} cannot be opened: {}", config.log_file, file_problem);
}

}  // namespace leakd::daemon
