#include "leakd/sim/scenario_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "leakd/hal/replay_daq.hpp"
#include "leakd/hal/replay_settings.hpp"
#include "leakd/hal/sim_daq.hpp"
#include "leakd/scenario/scenario.hpp"
#include "leakd/sim/event_log.hpp"
#include "leakd/sim/offline_loop.hpp"
#include "leakd/sim/recording_file.hpp"

namespace leakd::sim {
namespace {

std::vector<std::string> driven_valves(const common::Config& config) {
    std::vector<std::string> names;
    for (const auto& o : config.daq.outputs)
        names.push_back(o.valve);
    return names;
}

double elapsed(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

std::optional<LeakTruthSummary> leak_truth(const plant::Plant& plant,
                                           const plant::Scenario& scenario) {
    const plant::Truth& t = plant.truth();
    std::optional<LeakTruthSummary> best;
    for (const auto& leak : t.leaks) {
        if (!leak.started) continue;
        if (!best || leak.start_s < best->leak_start_s)
            best = LeakTruthSummary{leak.start_s, leak.position_m, leak.flow_m3s};
    }
    // Valves opened by an operator's command are leaks too (the HIL workflow).
    const double dz = plant.reach_length_m();
    for (const auto& cmd : scenario.valve_commands) {
        if (!(cmd.open_percent > 0.0) || cmd.t_s > t.t_s) continue;
        const auto idx = plant.valve_index(cmd.valve);
        if (!idx) continue;
        if (best && best->leak_start_s <= cmd.t_s) continue;
        const double node_position = std::round(plant.config().valves[*idx].position_m / dz) * dz;
        best = LeakTruthSummary{cmd.t_s, node_position, t.valve_flow_m3s[*idx]};
    }
    return best;
}

RunSummary run_scenario(const common::Config& config, const plant::Scenario& scenario,
                        const RunOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const plant::PlantConfig plant_config =
        scenario.plant ? *scenario.plant : common::configured_plant(config);
    hal::SimDaq daq(config.daq, plant_config, scenario, config.engine.sample_period_s);
    OfflineLoop loop(config, daq);
    EventLog events(options.events_path);
    RecordingFile record(options.record_path, driven_valves(config),
                         config.daq.measures_temperature());
    SummaryCollector summary;

    const double dt = config.engine.sample_period_s;
    const long cycles = std::lround(std::floor(scenario.duration_s / dt + 1e-9));
    const long progress_every = std::max(1L, std::lround(60.0 / dt));
    std::size_t next_command = 0;

    for (long k = 0; k < cycles; ++k) {
        // The operator's commands due by this cycle's time take effect with its write, as a
        // command popped by the daemon's loop would.
        while (next_command < scenario.valve_commands.size() &&
               scenario.valve_commands[next_command].t_s <= loop.next_t_s() + 1e-9) {
            const auto& c = scenario.valve_commands[next_command++];
            if (!loop.set_valve(c.valve, c.open_percent))
                throw std::runtime_error("scenario valve command: no analog output drives valve '" +
                                         c.valve + "' (daq.outputs)");
        }
        (void)loop.cycle();
        const core::Estimate& e = loop.estimate();
        summary.add(e);
        events.add(e);
        if (options.on_estimate) options.on_estimate(e);
        const daemon::Snapshot& snap = loop.snapshot();
        record.add(loop.input(), e,
                   std::span<const double>(snap.valve_percent.data(), snap.valve_count));
        if (options.progress && k % progress_every == 0)
            options.progress(static_cast<double>(k) / static_cast<double>(cycles));
    }
    record.close();
    RunSummary s = summary.finish(elapsed(start));
    score(s, leak_truth(daq.plant(), scenario));
    return s;
}

RunSummary run_replay(const common::Config& config, const std::string& input_csv,
                      const RunOptions& options) {
    const auto& r = config.daq.settings<hal::ReplaySettings>();
    hal::ReplayDaq daq(input_csv, config.engine.sample_period_s, r.resample, r.max_gap_s);
    return run_replay(config, daq, options);
}

RunSummary run_replay(const common::Config& config, hal::Daq& daq, const RunOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    OfflineLoop loop(config, daq);
    EventLog events(options.events_path);
    RecordingFile record(options.record_path, driven_valves(config),
                         config.daq.measures_temperature());
    SummaryCollector summary;
    const std::vector<double> percent(config.daq.outputs.size(), std::nan(""));
    const long progress_every = std::max(1L, std::lround(60.0 / config.engine.sample_period_s));
    for (;;) {
        if (options.max_cycles > 0 && loop.cycles() >= options.max_cycles) break;
        const OfflineLoop::Result r = loop.cycle();
        if (r == OfflineLoop::Result::exhausted) break;
        if (r == OfflineLoop::Result::bad_input) throw std::runtime_error(daq.last_error());
        summary.add(loop.estimate());
        events.add(loop.estimate());
        if (options.on_estimate) options.on_estimate(loop.estimate());
        record.add(loop.input(), loop.estimate(), percent);
        if (options.progress && options.expected_samples > 0 && loop.cycles() % progress_every == 0)
            options.progress(static_cast<double>(loop.cycles()) /
                             static_cast<double>(options.expected_samples));
    }
    record.close();
    RunSummary s = summary.finish(elapsed(start));
    s.missing_samples = static_cast<long>(daq.counters().missing_samples);
    return s;
}

}  // namespace leakd::sim
