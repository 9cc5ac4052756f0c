#include "leakd/daemon/peer_credentials.hpp"

#include <algorithm>
#include <cerrno>
#include <grp.h>
#include <sys/socket.h>
#include <unistd.h>

namespace leakd::daemon {

std::optional<PeerCredentials> peer_credentials(int fd) {
    ucred cred{};
    socklen_t len = sizeof cred;
    if (getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0) return std::nullopt;
    PeerCredentials p;
    p.pid = cred.pid;
    p.uid = cred.uid;
    p.gid = cred.gid;
    // The supplementary groups as they were when the peer connected (Linux ≥ 4.13).
    std::vector<gid_t> groups(64);
    for (int attempt = 0; attempt < 4; ++attempt) {
        socklen_t glen = static_cast<socklen_t>(groups.size() * sizeof(gid_t));
        if (getsockopt(fd, SOL_SOCKET, SO_PEERGROUPS, groups.data(), &glen) == 0) {
            groups.resize(glen / sizeof(gid_t));
            p.groups = std::move(groups);
            p.groups_known = true;
            break;
        }
        if (errno != ERANGE) break;
        groups.resize(glen / sizeof(gid_t) + 1);
    }
    return p;
}

std::optional<gid_t> group_id(const std::string& name) {
    if (name.empty()) return std::nullopt;
    group g{};
    group* found = nullptr;
    std::vector<char> buf(16384);
    while (getgrnam_r(name.c_str(), &g, buf.data(), buf.size(), &found) == ERANGE)
        buf.resize(buf.size() * 2);
    if (!found) return std::nullopt;
    return found->gr_gid;
}

bool may_operate(const PeerCredentials& peer, std::optional<gid_t> operator_group) {
    if (peer.uid == 0) return true;
    if (!operator_group) return false;
    if (peer.gid == *operator_group) return true;
    return std::find(peer.groups.begin(), peer.groups.end(), *operator_group) != peer.groups.end();
}

}  // namespace leakd::daemon
