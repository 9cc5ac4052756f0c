#include "leakd/daemon/unix_listener.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <grp.h>
#include <stdexcept>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <system_error>
#include <unistd.h>

#include "leakd/daemon/peer_credentials.hpp"

namespace leakd::daemon {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
    throw std::runtime_error("socket " + path + ": " + what + ": " +
                             std::system_category().message(err));
}

sockaddr_un address(const std::string& path) {
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    if (path.size() >= sizeof a.sun_path)
        throw std::runtime_error("socket " + path + ": the path is longer than " +
                                 std::to_string(sizeof a.sun_path - 1) + " bytes");
    std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
    return a;
}

/// True when something accepts connections on `path` (another leakd).
bool somebody_listens(const sockaddr_un& a) {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return false;
    const bool live = ::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
    ::close(fd);
    return live;
}

}  // namespace

UnixListener::UnixListener(const common::SocketConfig& config) : path_(config.path) {
    const sockaddr_un a = address(path_);
    std::error_code ec;
    const auto dir = std::filesystem::path(path_).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir, ec);

    struct stat st {};
    if (::lstat(path_.c_str(), &st) == 0) {
        if (!S_ISSOCK(st.st_mode))
            throw std::runtime_error("socket " + path_ + ": the path exists and is not a socket");
        if (somebody_listens(a))
            throw std::runtime_error("socket " + path_ +
                                     ": another leakd is running and listening on it");
        ::unlink(path_.c_str());  // stale, from a leakd that died
    }

    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) fail(path_, "socket()", errno);
    // The mode is set on the file after bind; a restrictive umask meanwhile keeps anyone from
    // connecting in between.
    const mode_t old = ::umask(0177);
    const int rc = ::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a);
    const int bind_errno = errno;
    ::umask(old);
    if (rc != 0) {
        ::close(fd_);
        fd_ = -1;
        fail(path_, "bind", bind_errno);
    }
    if (::stat(path_.c_str(), &st) == 0) {
        dev_ = st.st_dev;
        ino_ = st.st_ino;
    }
    if (!config.group.empty()) {
        const auto gid = group_id(config.group);
        if (!gid) {
            close();
            throw std::runtime_error("socket " + path_ + ": the group '" + config.group +
                                     "' (daemon.socket.group) does not exist");
        }
        if (::chown(path_.c_str(), static_cast<uid_t>(-1), *gid) != 0) {
            const int e = errno;
            close();
            fail(path_, "chown to group " + config.group, e);
        }
    }
    if (::chmod(path_.c_str(), static_cast<mode_t>(config.mode)) != 0) {
        const int e = errno;
        close();
        fail(path_, "chmod", e);
    }
    if (::listen(fd_, 128) != 0) {
        const int e = errno;
        close();
        fail(path_, "listen", e);
    }
}

UnixListener::~UnixListener() {
    close();
}

void UnixListener::close() {
    if (fd_ < 0) return;
    ::close(fd_);
    fd_ = -1;
    // Remove the file only if it is still ours (not a newer leakd's).
    struct stat st {};
    if (::stat(path_.c_str(), &st) == 0 && st.st_dev == dev_ && st.st_ino == ino_)
        ::unlink(path_.c_str());
}

}  // namespace leakd::daemon
