// comedi_vm_plant: the simulated plant on the far side of the comedi_test loopback.
// Each cycle it advances leakd::plant::Plant by one sample period, writes the instruments'
// loop voltages to the AO channels that loop back to leakd's AI channels, tells leakd the
// sample is there, waits for leakd's "done", and reads leakd's valve drives back through the
// AO → AI loopback (volts → mA → % → Plant::command_valve).
//
// Usage: comedi_vm_plant CONFIG SCENARIO FD_FROM_LEAKD FD_TO_LEAKD

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "leakd/config/config.hpp"
#include "leakd/hal/comedi_settings.hpp"
#include "leakd/hal/driver_registry.hpp"
#include "leakd/hal/valve_outputs.hpp"
#include "leakd/plant/plant.hpp"
#include "leakd/scenario/scenario.hpp"
#include "lockstep.hpp"
#include "loopback_wires.hpp"

namespace {

using namespace leakd;
using comedi_vm::Kind;

int run(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: comedi_vm_plant CONFIG SCENARIO FD_IN FD_OUT\n");
        return 2;
    }
    const auto started = std::chrono::steady_clock::now();
    const common::Config cfg = common::load_config(argv[1]);
    const plant::Scenario scenario = common::load_scenario(argv[2], cfg);
    const int in = std::atoi(argv[3]);
    const int out = std::atoi(argv[4]);
    plant::Plant p(common::configured_plant(cfg), scenario);
    const hal::ValveOutputs valves(cfg.daq);

    std::vector<unsigned> sensors, drives;
    for (const auto& i : cfg.daq.inputs)
        sensors.push_back(static_cast<unsigned>(i.channel));
    std::vector<std::size_t> plant_valve;
    for (const auto& o : cfg.daq.outputs) {
        drives.push_back(static_cast<unsigned>(o.channel));
        const auto idx = p.valve_index(o.valve);
        if (!idx) throw std::runtime_error("the plant has no valve " + o.valve);
        plant_valve.push_back(*idx);
    }
    comedi_vm::LoopbackWires wires(cfg.daq.settings<hal::ComediSettings>().device, sensors, drives,
                                   cfg.daq.ai_span.min_v, cfg.daq.ai_span.max_v);

    const double dt = cfg.engine.sample_period_s;
    comedi_vm::ToLeakd truth;
    truth.kind = Kind::truth;
    std::vector<double> drive_v(drives.size());
    for (std::uint64_t k = 0;; ++k) {
        if (k > 0) p.advance(dt);
        const plant::SensorFrame s = p.sensors();
        if (!wires.write(s.volts.data())) {
            std::fprintf(stderr, "plant: AO write failed: %s\n", wires.error().c_str());
            comedi_vm::send(out, comedi_vm::ToLeakd{Kind::failed, k, s.t_s});
            return 1;
        }
        comedi_vm::ToLeakd sample{Kind::sample, k, s.t_s};
        for (std::size_t i = 0; i < 4; ++i)
            sample.volts[i] = s.volts[i];
        if (!comedi_vm::send(out, sample)) return 1;
        comedi_vm::ToPlant reply;
        if (!comedi_vm::receive(in, reply)) return 1;
        if (reply.kind == Kind::stop) break;
        if (!wires.read(drive_v.data())) {
            std::fprintf(stderr, "plant: AI read failed: %s\n", wires.error().c_str());
            return 1;
        }
        for (std::size_t j = 0; j < drives.size(); ++j) {
            const double pct = hal::ValveOutputs::ma_to_percent(valves.volts_to_ma(j, drive_v[j]));
            p.command_valve(plant_valve[j], pct);
            if (pct > truth.valve_percent_seen) truth.valve_percent_seen = pct;
            if (pct > 0.5 && truth.leak_start_s < 0.0) {
                truth.leak_start_s = s.t_s;
                // The plant puts the valve on its nearest node.
                const auto* v = cfg.valve(cfg.daq.outputs[j].valve);
                const double dz = p.reach_length_m();
                truth.leak_position_m = std::round(v->position_m / dz) * dz;
            }
        }
    }
    const auto& t = p.truth();
    truth.t_s = t.t_s;
    truth.leak_flow_m3s = t.leak_flow_m3s;
    truth.mean_friction = t.mean_friction;
    if (truth.leak_start_s < 0.0 && !t.leaks.empty() && t.leaks[0].started) {
        truth.leak_start_s = t.leaks[0].start_s;
        truth.leak_position_m = t.leaks[0].position_m;
    }
    truth.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return comedi_vm::send(out, truth) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        leakd::hal::register_linked_drivers();
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "comedi_vm_plant: %s\n", e.what());
        return 1;
    }
}
