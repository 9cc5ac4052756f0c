#pragma once
// `--events NDJSON`: the events leakd would publish on its socket (alarm, isolation, fault,
// state, acknowledged, rearmed), one JSON object a line, encoded as the daemon encodes them.

#include <cstdint>
#include <fstream>
#include <string>

#include "leakd/core/estimate.hpp"

namespace leakd::sim {

class EventLog {
  public:
    /// An empty path: events are dropped. Throws std::runtime_error when the file cannot be
    /// written.
    explicit EventLog(const std::string& path);

    /// Writes the events of this estimate (its `events` flags).
    void add(const core::Estimate& e);
    [[nodiscard]] std::uint64_t written() const { return seq_; }

  private:
    void write(const std::string& line);
    std::ofstream out_;
    std::string path_;
    bool enabled_ = false;
    std::uint64_t seq_ = 0;
    core::EngineState previous_ = core::EngineState::starting;
    std::uint8_t fault_mask_ = 0;
};

}  // namespace leakd::sim
