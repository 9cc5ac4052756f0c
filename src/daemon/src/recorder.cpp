#include "leakd/daemon/recorder.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <stdexcept>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>

#include "leakd/core/sample.hpp"

namespace leakd::daemon {
namespace {

constexpr std::size_t flush_bytes = 1 << 20;   // write early past 1 MiB (simulated clock)
constexpr std::size_t max_buffer = 64u << 20;  // what is kept while the disk refuses

void put(std::string& out, double v) {
    if (!std::isfinite(v)) return;  // an empty cell: no value
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest exact form
    out.append(buf, r.ptr);
}

void put(std::string& out, std::uint64_t v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

}  // namespace

double monotonic_s() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

Recorder::Recorder(common::RecordingConfig config, std::vector<std::string> valves,
                   bool temperatures)
    : config_(std::move(config)), format_(std::move(valves), temperatures) {}

Recorder::~Recorder() {
    close();
}

std::string Recorder::header() const {
    std::string h = format_.header();
    h.pop_back();  // its newline
    return h + ",cycle,outputs,wake_latency_us,skipped_periods";
}

void Recorder::open() {
    if (!config_.enabled) return;
    std::error_code ec;
    std::filesystem::create_directories(config_.dir, ec);
    if (ec)
        throw std::runtime_error("recording directory " + config_.dir +
                                 " cannot be created: " + ec.message());
    open_file();
    if (fd_ < 0) throw std::runtime_error(error_);
}

void Recorder::open_file() {
    now_wall_s_ = monotonic_s();
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
    std::error_code ec;
    std::filesystem::create_directories(config_.dir, ec);
    for (int attempt = 0; attempt < 1000; ++attempt) {
        char serial[16];
        std::snprintf(serial, sizeof serial, "%03llu",
                      static_cast<unsigned long long>(file_serial_++ % 1000));
        const std::string p = config_.dir + "/leakd-" + stamp + "-" + serial + ".csv";
        fd_ = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0640);
        if (fd_ >= 0) {
            path_ = p;
            break;
        }
        if (errno != EEXIST) {
            error_ =
                "recording " + p + " cannot be created: " + std::system_category().message(errno);
            return;
        }
    }
    if (fd_ < 0) return;
    error_.clear();
    file_bytes_ = 0;
    opened_wall_s_ = now_wall_s_;
    last_flush_wall_s_ = now_wall_s_;
    buffer_ += header();
    buffer_ += '\n';
    prune();
}

void Recorder::prune() {
    if (config_.max_files <= 0) return;
    // Oldest first by modification time (names sort by time too, but not across restarts
    // within one second).
    std::vector<std::pair<std::filesystem::file_time_type, std::filesystem::path>> files;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(config_.dir, ec)) {
        const auto name = e.path().filename().string();
        if (name.starts_with("leakd-") && name.ends_with(".csv") && e.path() != path_)
            files.emplace_back(std::filesystem::last_write_time(e.path(), ec), e.path());
    }
    std::sort(files.begin(), files.end());
    const auto keep = static_cast<std::size_t>(config_.max_files - 1);  // and the current one
    for (std::size_t i = 0; i + keep < files.size(); ++i)
        std::filesystem::remove(files[i].second, ec);
}

void Recorder::append(const Snapshot& s) {
    if (!config_.enabled) return;
    if (fd_ >= 0 &&
        (file_bytes_ + buffer_.size() >= static_cast<std::uint64_t>(config_.max_file_bytes) ||
         now_wall_s_ - opened_wall_s_ >= config_.max_file_age_s))
        reopen();
    if (buffer_.size() > max_buffer) {
        ++rows_lost_;
        return;
    }
    // The required columns always hold a number (docs/recording.md), so that every recording
    // replays: a channel without a value (a failed read) repeats its last one, and its status
    // column says why. The temperatures are optional columns: a failed one is written as nan.
    core::Sample sample = s.sample;
    for (std::size_t i = 0; i < core::channel_count; ++i) {
        double* v = i == 0   ? &sample.q_in_m3s
                    : i == 1 ? &sample.q_out_m3s
                    : i == 2 ? &sample.h_in_m
                             : &sample.h_out_m;
        if (std::isfinite(*v))
            last_value_[i] = *v;
        else
            *v = last_value_[i];
    }
    format_.append_row(sample, s.ma, s.estimate,
                       std::span<const double>(s.valve_percent.data(), s.valve_count), buffer_);
    buffer_.pop_back();  // the shared columns' newline: the daemon's own columns follow
    std::string& b = buffer_;
    b += ',';
    put(b, s.cycle);
    b += ',';
    b += safe_reason_name(s.safe_reason);
    b += ',';
    put(b, static_cast<double>(s.wake_latency_ns) / 1000.0);
    b += ',';
    put(b, static_cast<std::uint64_t>(s.skipped_periods));
    b += '\n';
    ++rows_total_;
    if (buffer_.size() >= flush_bytes) flush();
}

void Recorder::flush() {
    if (fd_ < 0 || buffer_.empty()) return;
    std::size_t done = 0;
    while (done < buffer_.size()) {
        const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            error_ =
                "recording " + path_ + ": write failed: " + std::system_category().message(errno);
            break;
        }
        done += static_cast<std::size_t>(n);
    }
    file_bytes_ += done;
    buffer_.erase(0, done);
    if (done > 0) ::fdatasync(fd_);
    // Everything was written: the disk takes rows again (the error, if any, is over).
    if (buffer_.empty()) error_.clear();
    last_flush_wall_s_ = now_wall_s_;
}

void Recorder::tick(double wall_s) {
    now_wall_s_ = wall_s;
    if (wall_s - last_flush_wall_s_ < config_.flush_period_s) return;
    // No file (the directory refused a new one at a rotation or a reopen): try again, as
    // often as rows would be written, and keep the rows meanwhile (bounded, rows_lost).
    if (config_.enabled && fd_ < 0) {
        last_flush_wall_s_ = wall_s;
        open_keeping_rows();
    }
    flush();
}

void Recorder::open_keeping_rows() {
    // Rows not written yet go to the new file after its header.
    std::string pending;
    pending.swap(buffer_);
    open_file();
    buffer_ += pending;
}

void Recorder::reopen() {
    if (!config_.enabled) return;
    flush();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    open_keeping_rows();
}

void Recorder::close() {
    flush();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

}  // namespace leakd::daemon
