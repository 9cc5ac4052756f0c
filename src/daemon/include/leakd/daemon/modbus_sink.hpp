#pragma once
// The Modbus TCP output (docs/scada.md): a snapshot sink that keeps the register image of the
// newest cycle and publishes it to the Modbus server's thread on every tick, and executes the
// coil writes that thread hands over (an eventfd watched by the supervisor's EventLoop)
// through the CommandDesk, as the socket's commands are: the same checks, the same log lines,
// with the client's address for identity. Off unless modbus.enabled.

#include <memory>
#include <string>
#include <vector>

#include "leakd/config/config.hpp"
#include "leakd/daemon/command_desk.hpp"
#include "leakd/daemon/event_loop.hpp"
#include "leakd/daemon/modbus_allow_list.hpp"
#include "leakd/daemon/modbus_server.hpp"
#include "leakd/daemon/snapshot_sink.hpp"

namespace leakd::daemon {

class ModbusSink final : public SnapshotSink {
  public:
    /// `valves`: the output names in output order; `wall_period_s`: one period in wall time
    /// (the stale limit is modbus.stale_after_periods of them).
    ModbusSink(const common::Config& config, std::vector<std::string> valves, EventLoop& events,
               CommandDesk& desk, double wall_period_s);
    ~ModbusSink() override;

    void open() override;
    void on_snapshot(const Snapshot& s) override;
    void tick(double wall_s) override;
    void reconfigure(const common::Config& config) override;
    void close() override;

  private:
    void execute_commands();
    /// Why this front end refuses the command (empty: it may): modbus.allow_commands, the
    /// allow-list, modbus.allow_valve_tests.
    [[nodiscard]] std::string refusal(const ModbusServer::Command& cmd) const;
    void log_notes();

    common::ModbusConfig config_;
    bool measures_temperature_;
    std::vector<std::string> valves_;
    EventLoop& events_;
    CommandDesk& desk_;
    double wall_period_s_;
    ModbusAllowList allow_;
    std::shared_ptr<ModbusServer> server_;  ///< shared with the desk's pending callbacks
    Snapshot latest_{};
    bool fresh_ = false;
};

}  // namespace leakd::daemon
