#pragma once
// Who is at the other end of a Unix socket (SO_PEERCRED, SO_PEERGROUPS), and whether that
// peer may operate valves: root, or a member of the operator group (primary or
// supplementary).

#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace leakd::daemon {

struct PeerCredentials {
    pid_t pid = 0;
    uid_t uid = static_cast<uid_t>(-1);
    gid_t gid = static_cast<gid_t>(-1);
    std::vector<gid_t> groups;  ///< supplementary groups (SO_PEERGROUPS)
    bool groups_known = false;  ///< SO_PEERGROUPS answered
};

/// The credentials of the peer of a connected socket; nullopt when the kernel refuses.
std::optional<PeerCredentials> peer_credentials(int fd);

/// A group's id by name; nullopt when there is no such group.
std::optional<gid_t> group_id(const std::string& name);

/// Root, or the operator group is the peer's primary or one of its supplementary groups.
bool may_operate(const PeerCredentials& peer, std::optional<gid_t> operator_group);

}  // namespace leakd::daemon
