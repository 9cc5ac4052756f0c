#include "leakd/daemon/daq_channel_lock.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <sys/file.h>
#include <system_error>
#include <unistd.h>

namespace leakd::daemon {

std::string lock_file_name(const std::string& claim) {
    std::string out;
    for (const char c : claim) {
        const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                           (c >= '0' && c <= '9') || c == '-' || c == '.';
        if (plain)
            out.push_back(c);
        else if (!out.empty() && out.back() != '_')
            out.push_back('_');
    }
    return out + ".lock";
}

DaqChannelLock::DaqChannelLock(const std::string& dir, const std::vector<std::string>& claims,
                               const std::string& holder) {
    const std::set<std::string> unique(claims.begin(), claims.end());
    if (unique.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    for (const auto& claim : unique) {
        const std::string path = dir + "/" + lock_file_name(claim);
        const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        // "cannot lock the DAQ channel <claim>: <path>: <why>"
        auto cannot_lock = [&](int e) {
            std::string m = "cannot lock the DAQ channel " + claim;
            m += ": ";
            m += path;
            m += ": ";
            m += std::system_category().message(e);
            return m;
        };
        if (fd < 0) {
            std::string why = cannot_lock(errno);
            release();
            why += " (daemon.lock_dir)";
            throw std::runtime_error(why);
        }
        if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
            const int e = errno;
            char buf[512] = {};
            const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
            std::string other = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
            while (!other.empty() && other.back() == '\n')
                other.pop_back();
            ::close(fd);
            release();
            if (e == EWOULDBLOCK) {
                std::string m = "the DAQ channel " + claim;
                m += " is in use by another leakd (";
                m += other.empty() ? "holder unknown" : other;
                m += ", lock ";
                m += path;
                m += "): two instances cannot share a channel";
                throw std::runtime_error(m);
            }
            throw std::runtime_error(cannot_lock(e));
        }
        // Ours now: say who holds it (without the text the lock still holds; another
        // instance's message then says "holder unknown").
        const std::string text = holder + "\n";
        if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, text.data(), text.size(), 0);
        fds_.push_back(fd);
    }
}

DaqChannelLock::~DaqChannelLock() {
    release();
}

void DaqChannelLock::release() noexcept {
    for (const int fd : fds_)
        ::close(fd);
    fds_.clear();
}

}  // namespace leakd::daemon
