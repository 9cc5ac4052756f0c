#include "leakd/daemon/modbus_sink.hpp"

#include <spdlog/spdlog.h>

namespace leakd::daemon {
namespace {

ModbusServer::Verdict verdict_of(RemoteOutcome o) {
    switch (o) {
        case RemoteOutcome::done:
            return ModbusServer::Verdict::done;
        case RemoteOutcome::not_permitted:
            return ModbusServer::Verdict::not_permitted;
        case RemoteOutcome::invalid:
            return ModbusServer::Verdict::invalid;
        case RemoteOutcome::refused:
            break;
    }
    return ModbusServer::Verdict::refused;
}

}  // namespace

ModbusSink::ModbusSink(const common::Config& config, std::vector<std::string> valves,
                       EventLoop& events, CommandDesk& desk, double wall_period_s)
    : config_(config.modbus),
      measures_temperature_(config.daq.measures_temperature()),
      valves_(std::move(valves)),
      events_(events),
      desk_(desk),
      wall_period_s_(wall_period_s),
      allow_(config.modbus.allow_from) {}

ModbusSink::~ModbusSink() {
    if (server_) server_->stop();
}

void ModbusSink::open() {
    if (!config_.enabled) return;
    server_ = std::make_shared<ModbusServer>(config_, valves_.size(),
                                             config_.stale_after_periods * wall_period_s_);
    server_->start();
    events_.watch(server_->command_fd(), [this] { execute_commands(); });
    spdlog::info("modbus: listening on {} port {} (unit {}, {} clients at most, commands {})",
                 config_.listen, server_->port(), config_.unit_id, config_.max_clients,
                 config_.allow_commands ? "allowed from the allow-list" : "refused");
}

void ModbusSink::on_snapshot(const Snapshot& s) {
    if (!server_) return;
    latest_ = s;
    fresh_ = true;
}

void ModbusSink::tick(double wall_s) {
    if (!server_) return;
    if (fresh_) {
        server_->publish(
            modbus_map::image_of(latest_, config_.float_word_order, measures_temperature_), wall_s);
        fresh_ = false;
    }
    log_notes();
}

void ModbusSink::reconfigure(const common::Config& config) {
    // What applies at once: who may command. The socket and the limits apply at restart.
    config_.allow_commands = config.modbus.allow_commands;
    config_.allow_from = config.modbus.allow_from;
    config_.allow_valve_tests = config.modbus.allow_valve_tests;
    allow_ = ModbusAllowList(config_.allow_from);
}

void ModbusSink::close() {
    if (!server_) return;
    server_->stop();
    log_notes();
}

void ModbusSink::log_notes() {
    for (const auto& n : server_->take_notes()) {
        if (n.warning)
            spdlog::warn("modbus: {}", n.text);
        else
            spdlog::debug("modbus: {}", n.text);
    }
}

std::string ModbusSink::refusal(const ModbusServer::Command& cmd) const {
    if (!config_.allow_commands) return "Modbus commands are not allowed (modbus.allow_commands)";
    if (!allow_.allows(cmd.peer)) return "the client's address is not in modbus.allow_from";
    const bool valve = cmd.kind == ModbusServer::CommandKind::valve_open ||
                       cmd.kind == ModbusServer::CommandKind::valve_close;
    if (valve && !config_.allow_valve_tests)
        return "valve tests through Modbus are not allowed (modbus.allow_valve_tests)";
    return {};
}

void ModbusSink::execute_commands() {
    for (const auto& cmd : server_->take_commands()) {
        RemoteRequest r;
        r.who = "modbus client " + address_text(cmd.peer);
        r.not_permitted = refusal(cmd);
        r.done = [server = std::weak_ptr<ModbusServer>(server_), token = cmd.token](
                     RemoteOutcome o, const std::string&) {
            if (auto s = server.lock()) s->answer(token, verdict_of(o));
        };
        switch (cmd.kind) {
            case ModbusServer::CommandKind::ack:
                desk_.submit(std::move(r), RtCommandKind::ack);
                break;
            case ModbusServer::CommandKind::rearm:
                desk_.submit(std::move(r), RtCommandKind::rearm);
                break;
            case ModbusServer::CommandKind::valve_open:
            case ModbusServer::CommandKind::valve_close: {
                protocol::ValveCommand v;
                v.valve = cmd.output < valves_.size() ? valves_[cmd.output] : "?";
                v.open_percent = cmd.kind == ModbusServer::CommandKind::valve_open ? 100.0 : 0.0;
                desk_.submit(std::move(r), v);
                break;
            }
        }
    }
}

}  // namespace leakd::daemon
