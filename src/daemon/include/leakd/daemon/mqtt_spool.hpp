#pragma once
// The MQTT publisher's spool: alarm, isolation and fault messages on disk until the broker has
// acknowledged them (QoS 1 PUBACK), so that neither a broker outage nor a restart of leakd
// loses one (docs/fleet.md "Nothing lost"). An append-only file of records `topic TAB payload
// LF`, read from an offset in order, truncated once every record is acknowledged. Thread-safe:
// the supervisor appends, the publisher's thread reads and acknowledges.

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace leakd::daemon {

struct SpoolRecord {
    std::string topic;
    std::string payload;
    std::uint64_t end = 0;  ///< offset just past the record: the next one's start
};

class MqttSpool {
  public:
    /// Opens or creates `dir`/spool. Records left by an earlier run are kept; a corrupt or
    /// partial one is logged, the original file preserved beside it (spool.corrupt-<unix time>)
    /// and the good records kept in order. When the directory cannot be used the spool lives
    /// in memory (a memfd) and says so: a restart then loses what it holds.
    MqttSpool(const std::string& dir, std::int64_t max_bytes, bool fsync);
    ~MqttSpool();
    MqttSpool(const MqttSpool&) = delete;
    MqttSpool& operator=(const MqttSpool&) = delete;

    /// Appends a record (and fdatasyncs it when configured). False when the spool is full
    /// (max_bytes) or the write failed; the reason is in last_error().
    bool append(std::string_view topic, std::string_view payload);
    /// The record starting at `offset`, if a whole one is there.
    std::optional<SpoolRecord> read_at(std::uint64_t offset);
    /// Every record before `end` is acknowledged. When that is all of them the file is
    /// truncated and true returned: offsets start again at 0.
    bool acknowledged(std::uint64_t end);

    [[nodiscard]] std::uint64_t pending() const;  ///< records not yet acknowledged
    [[nodiscard]] std::uint64_t size_bytes() const;
    [[nodiscard]] std::uint64_t recovered() const { return recovered_; }  ///< at open
    [[nodiscard]] std::uint64_t corrupt() const { return corrupt_; }      ///< skipped at open
    [[nodiscard]] const std::string& path() const { return path_; }
    [[nodiscard]] bool on_disk() const { return on_disk_; }
    [[nodiscard]] std::string last_error() const;

  private:
    void recover();
    void open_in_memory(const std::string& why);

    mutable std::mutex mutex_;
    std::string path_;
    int fd_ = -1;
    bool on_disk_ = false;
    std::int64_t max_bytes_;
    bool fsync_;
    std::uint64_t size_ = 0;
    std::uint64_t pending_ = 0;
    std::uint64_t acked_end_ = 0;
    std::uint64_t recovered_ = 0;
    std::uint64_t corrupt_ = 0;
    std::string last_error_;
};

}  // namespace leakd::daemon
