#include "leakd/daemon/mqtt_spool.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <sys/mman.h>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>
#include <vector>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace leakd::daemon {
namespace {

std::string errno_text() {
    return std::system_category().message(errno);
}

bool write_all(int fd, const char* p, std::size_t n) {
    while (n > 0) {
        const ssize_t w = ::write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return false;
        }
        p += w;
        n -= static_cast<std::size_t>(w);
    }
    return true;
}

/// A record as the publisher wrote it: a topic without wildcards, a tab, a JSON object.
bool valid_record(std::string_view line) {
    const auto tab = line.find('\t');
    if (tab == 0 || tab == std::string_view::npos) return false;
    const auto topic = line.substr(0, tab);
    if (topic.find_first_of("+#") != std::string_view::npos) return false;
    const auto payload = line.substr(tab + 1);
    if (payload.empty() || payload.front() != '{') return false;
    return nlohmann::json::accept(payload);
}

}  // namespace

MqttSpool::MqttSpool(const std::string& dir, std::int64_t max_bytes, bool fsync)
    : path_(dir + "/spool"), max_bytes_(max_bytes), fsync_(fsync) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0640);
    if (fd_ < 0) {
        open_in_memory("cannot open " + path_ + ": " + errno_text());
        return;
    }
    on_disk_ = true;
    recover();
}

MqttSpool::~MqttSpool() {
    if (fd_ >= 0) ::close(fd_);
}

void MqttSpool::open_in_memory(const std::string& why) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = ::memfd_create("leakd-mqtt-spool", MFD_CLOEXEC);
    on_disk_ = false;
    size_ = pending_ = acked_end_ = 0;
    last_error_ = why;
    spdlog::error(
        "MQTT spool: {}; alarm, isolation and fault messages are kept in memory only "
        "(a restart of leakd loses those the broker has not acknowledged)",
        why);
}

void MqttSpool::recover() {
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
        open_in_memory("cannot stat " + path_ + ": " + errno_text());
        return;
    }
    std::string text(static_cast<std::size_t>(st.st_size), '\0');
    std::size_t got = 0;
    while (got < text.size()) {
        const ssize_t r =
            ::pread(fd_, text.data() + got, text.size() - got, static_cast<off_t>(got));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) break;
        got += static_cast<std::size_t>(r);
    }
    text.resize(got);
    std::string good;
    std::size_t start = 0;
    while (start < text.size()) {
        const auto nl = text.find('\n', start);
        const std::string_view line(text.data() + start,
                                    (nl == std::string::npos ? text.size() : nl) - start);
        if (nl != std::string::npos && valid_record(line)) {
            good.append(line);
            good.push_back('\n');
            ++recovered_;
        } else {
            ++corrupt_;
        }
        if (nl == std::string::npos) break;
        start = nl + 1;
    }
    if (corrupt_ > 0) {
        // Keep what could not be read for a human; deliver the rest, in order.
        const std::string aside = path_ + ".corrupt-" + std::to_string(std::time(nullptr));
        std::error_code ec;
        std::filesystem::copy_file(path_, aside, std::filesystem::copy_options::overwrite_existing,
                                   ec);
        spdlog::error(
            "MQTT spool {}: {} corrupt or partial record(s) skipped (the file is "
            "preserved as {}{}); {} good record(s) kept",
            path_, corrupt_, aside, ec ? ": copy failed, " + ec.message() : "", recovered_);
        const std::string tmp = path_ + ".tmp";
        const int t = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
        if (t < 0 || !write_all(t, good.data(), good.size()) || ::fdatasync(t) != 0 ||
            ::rename(tmp.c_str(), path_.c_str()) != 0) {
            const std::string why = "cannot rewrite " + path_ + ": " + errno_text();
            if (t >= 0) ::close(t);
            open_in_memory(why);
            (void)write_all(fd_, good.data(), good.size());
            size_ = good.size();
            pending_ = recovered_;
            return;
        }
        ::close(t);
        ::close(fd_);
        fd_ = ::open(path_.c_str(), O_RDWR | O_CLOEXEC);
        if (fd_ < 0) {
            open_in_memory("cannot reopen " + path_ + ": " + errno_text());
            (void)write_all(fd_, good.data(), good.size());
        }
    }
    size_ = good.size();
    pending_ = recovered_;
    if (recovered_ > 0)
        spdlog::info("MQTT spool {}: {} message(s) from an earlier run to deliver", path_,
                     recovered_);
}

bool MqttSpool::append(std::string_view topic, std::string_view payload) {
    std::string rec;
    rec.reserve(topic.size() + payload.size() + 2);
    rec.append(topic);
    rec.push_back('\t');
    rec.append(payload);
    rec.push_back('\n');
    const std::scoped_lock lock(mutex_);
    if (static_cast<std::int64_t>(size_ + rec.size()) > max_bytes_) {
        last_error_ = "spool full (" + std::to_string(size_) + " bytes, mqtt.spool_max_bytes " +
                      std::to_string(max_bytes_) + ")";
        return false;
    }
    const ssize_t w = ::pwrite(fd_, rec.data(), rec.size(), static_cast<off_t>(size_));
    if (w != static_cast<ssize_t>(rec.size())) {
        last_error_ =
            "write to " + path_ + " failed: " + (w < 0 ? errno_text() : std::string("short write"));
        // A partial record is overwritten by the next append (offsets are ours, not the file's).
        return false;
    }
    if (fsync_ && on_disk_ && ::fdatasync(fd_) != 0)
        last_error_ = "fdatasync of " + path_ + " failed: " + errno_text();
    size_ += rec.size();
    ++pending_;
    return true;
}

std::optional<SpoolRecord> MqttSpool::read_at(std::uint64_t offset) {
    const std::scoped_lock lock(mutex_);
    if (offset >= size_) return std::nullopt;
    std::string buf;
    std::size_t chunk = 4096;
    for (;;) {
        const std::size_t want = std::min<std::uint64_t>(chunk, size_ - offset);
        buf.resize(want);
        std::size_t got = 0;
        while (got < want) {
            const ssize_t r =
                ::pread(fd_, buf.data() + got, want - got, static_cast<off_t>(offset + got));
            if (r < 0 && errno == EINTR) continue;
            if (r <= 0) return std::nullopt;
            got += static_cast<std::size_t>(r);
        }
        const auto nl = buf.find('\n');
        if (nl != std::string::npos) {
            const auto tab = buf.find('\t');
            if (tab == std::string::npos || tab > nl) return std::nullopt;
            return SpoolRecord{buf.substr(0, tab), buf.substr(tab + 1, nl - tab - 1),
                               offset + nl + 1};
        }
        if (want == size_ - offset) return std::nullopt;  // no whole record
        chunk *= 4;
    }
}

bool MqttSpool::acknowledged(std::uint64_t end) {
    const std::scoped_lock lock(mutex_);
    if (end <= acked_end_) return false;
    // Count the records in (acked_end_, end]: their newlines.
    std::string buf(static_cast<std::size_t>(end - acked_end_), '\0');
    if (::pread(fd_, buf.data(), buf.size(), static_cast<off_t>(acked_end_)) ==
        static_cast<ssize_t>(buf.size())) {
        const auto n = static_cast<std::uint64_t>(std::count(buf.begin(), buf.end(), '\n'));
        pending_ = n > pending_ ? 0 : pending_ - n;
    }
    acked_end_ = end;
    if (end < size_) return false;
    if (::ftruncate(fd_, 0) != 0) {
        last_error_ = "truncating " + path_ + " failed: " + errno_text();
        return false;
    }
    if (fsync_ && on_disk_) (void)::fdatasync(fd_);
    size_ = acked_end_ = pending_ = 0;
    return true;
}

std::uint64_t MqttSpool::pending() const {
    const std::scoped_lock lock(mutex_);
    return pending_;
}

std::uint64_t MqttSpool::size_bytes() const {
    const std::scoped_lock lock(mutex_);
    return size_;
}

std::string MqttSpool::last_error() const {
    const std::scoped_lock lock(mutex_);
    return last_error_;
}

}  // namespace leakd::daemon
