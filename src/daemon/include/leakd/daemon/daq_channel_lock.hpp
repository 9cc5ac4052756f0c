#pragma once
// Two leakd instances on one PC must not drive the same DAQ channels (docs/fleet.md
// "Instances"): each channel the driver claims (Daq::claims) is a file in daemon.lock_dir held
// with flock(2) for the life of the process. The kernel releases it however the process ends
// (SIGKILL included), so a lock is never stale; the file names its holder for the message.

#include <string>
#include <vector>

namespace leakd::daemon {

class DaqChannelLock {
  public:
    /// Takes every claim (duplicates once). Throws std::runtime_error naming the claim and its
    /// holder (pid and configuration) when another process holds one, or naming the directory
    /// when it cannot be used. `holder`: what the files say of this process.
    DaqChannelLock(const std::string& dir, const std::vector<std::string>& claims,
                   const std::string& holder);
    ~DaqChannelLock();
    DaqChannelLock(const DaqChannelLock&) = delete;
    DaqChannelLock& operator=(const DaqChannelLock&) = delete;

    [[nodiscard]] std::size_t held() const { return fds_.size(); }

  private:
    void release() noexcept;
    std::vector<int> fds_;
};

/// The lock file's name for a claim: "/dev/comedi0 AI 2" → "dev_comedi0_AI_2.lock".
std::string lock_file_name(const std::string& claim);

}  // namespace leakd::daemon
