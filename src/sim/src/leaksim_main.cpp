// leaksim: the offline tool (docs/leaksim.md): run a scenario against the simulated plant,
// replay a recording, sweep many leaks, impose a simulated leak on a real recording, tune the
// threshold, run the plant alone.
// Exit codes: 0 the run completed (whatever it found); 2 bad arguments or input.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "leakd/config/config.hpp"
#include "leakd/config/config_error.hpp"
#include "leakd/config/daq_drivers.hpp"
#include "leakd/hal/daq.hpp"
#include "leakd/hal/driver_registry.hpp"
#include "leakd/plant/plant.hpp"
#include "leakd/scenario/scenario.hpp"
#include "leakd/sim/impose.hpp"
#include "leakd/sim/scenario_run.hpp"
#include "leakd/sim/sweep.hpp"
#include "leakd/sim/threshold_tuning.hpp"

namespace {

using namespace leakd;

/// --set dotted.key=value overrides of the configuration (all subcommands).
std::vector<std::string> g_overrides;

/// A progress line on stderr, only when it is a terminal.
class Progress {
  public:
    explicit Progress(std::string what)
        : what_(std::move(what)), tty_(isatty(STDERR_FILENO) == 1) {}
    void show(double fraction, const std::string& extra = {}) {
        if (!tty_) return;
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
        std::fprintf(stderr, "\r%s %5.1f %% %s eta %4.0f s   ", what_.c_str(), 100 * fraction,
                     extra.c_str(), eta);
        std::fflush(stderr);
        shown_ = true;
    }
    ~Progress() {
        if (shown_) std::fprintf(stderr, "\r%*s\r", 79, "");
    }

  private:
    std::string what_;
    bool tty_;
    bool shown_ = false;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

void print_last_line(const nlohmann::json& j) {
    std::cout << j.dump() << std::endl;
}

int cmd_run(const std::string& config_path, const std::string& scenario_path,
            std::optional<std::uint64_t> seed, const std::string& record,
            const std::string& events) {
    const common::Config config = common::load_config(config_path, g_overrides);
    plant::Scenario scenario = common::load_scenario(scenario_path, config);
    if (seed) scenario.seed = *seed;
    Progress progress("leaksim run");
    sim::RunOptions o;
    o.record_path = record;
    o.events_path = events;
    o.progress = [&](double f) { progress.show(f); };
    const sim::RunSummary s = sim::run_scenario(config, scenario, o);
    print_last_line(sim::to_json(s));
    return 0;
}

/// The registered drivers' names, "comedi, sim, replay".
std::string driver_names() {
    std::string names;
    for (const auto& r : common::daq_driver_readers())
        names += (names.empty() ? "" : ", ") + r.name;
    return names;
}

/// `leaksim replay`: the detector on a registered driver, the recording of --input (replay) by
/// default; --cycles bounds a driver that never runs out (comedi, sim).
int cmd_replay(const std::string& config_path, const std::string& driver, const std::string& input,
               long cycles, const std::string& record, const std::string& events) {
    common::Config config = common::load_config(config_path, g_overrides);
    config.daq.driver = driver;
    const hal::Driver* d = hal::find_driver(driver);
    if (!d) throw std::runtime_error("--driver: no driver '" + driver + "' in leaksim");
    if (!input.empty()) {
        if (!d->set_input)
            throw std::runtime_error("--input: the " + driver + " driver plays no file");
        d->set_input(config, input);
    }
    const std::unique_ptr<hal::Daq> daq = hal::make_daq(config);
    sim::RunOptions o;
    o.record_path = record;
    o.events_path = events;
    o.max_cycles = cycles;
    const sim::RunSummary s = sim::run_replay(config, *daq, o);
    print_last_line(sim::to_json(s));
    return 0;
}

/// A stage of a longer job on the progress line: [lo, hi] of the whole.
std::function<void(double)> stage(Progress& progress, double lo, double hi) {
    return [&progress, lo, hi](double f) { progress.show(lo + (hi - lo) * f); };
}

int cmd_impose(const std::string& config_path, const std::string& scenario_path,
               const sim::ImposeOptions& io, const std::string& out, const std::string& record,
               const std::string& events, const std::string& summary) {
    const common::Config config = common::load_config(config_path, g_overrides);
    const plant::Scenario scenario = common::load_scenario(scenario_path, config);
    Progress progress("leaksim impose");
    const sim::Imposer imposer(config, scenario, scenario_path, io, stage(progress, 0.0, 0.25));
    const sim::ImposedData data =
        imposer.impose(imposer.scenario(), io.shift_s, stage(progress, 0.25, 0.5));
    if (data.source.duration_cut())
        std::cerr << "leaksim impose: " << scenario_path << ": the scenario's "
                  << data.source.scenario_duration_s << " s are cut to the recording's "
                  << data.source.duration_s << " s\n";
    if (!out.empty()) {
        sim::write_replay_csv(data, out);
        nlohmann::json j = {{"out", out}, {"rows", data.rows()}};
        if (data.truth) {
            j["truth"] = {{"leak_start_s", data.truth->leak_start_s},
                          {"position_m", data.truth->position_m},
                          {"leak_flow_m3s", data.truth->leak_flow_m3s}};
        } else {
            j["truth"] = nullptr;
        }
        j["imposed"] = sim::to_json(data.source);
        if (summary == "text") {
            std::cout << "wrote " << data.rows() << " rows to " << out << "\n";
        } else {
            print_last_line(j);
        }
        return 0;
    }
    sim::RunOptions o;
    o.record_path = record;
    o.events_path = events;
    o.progress = stage(progress, 0.5, 1.0);
    const sim::RunSummary s = sim::run_imposed(config, data, o);
    if (summary == "text") {
        std::cout << sim::to_text(s);
    } else {
        print_last_line(sim::to_json(s));
    }
    return 0;
}

int cmd_sweep(const std::string& config_path, const std::string& scenario_path, int seeds,
              const std::string& positions, const std::string& leaks, int jobs,
              const std::string& markdown, const std::optional<sim::ImposeOptions>& impose) {
    const common::Config config = common::load_config(config_path, g_overrides);
    const plant::Scenario scenario = common::load_scenario(scenario_path, config);
    sim::SweepOptions o;
    o.seeds = seeds;
    o.impose = impose;
    o.scenario_path = scenario_path;
    if (!positions.empty()) o.positions = sim::parse_positions(positions);
    if (!leaks.empty()) o.leaks = sim::parse_leak_sizes(leaks);
    o.jobs = jobs;
    Progress progress("leaksim sweep");
    o.on_case = [&](const sim::CaseResult& r, std::size_t done, std::size_t total) {
        std::cout << sim::case_json(r).dump() << std::endl;
        progress.show(static_cast<double>(done) / static_cast<double>(total),
                      std::to_string(done) + "/" + std::to_string(total));
    };
    const auto cases = sim::sweep_cases(config, scenario, o);
    const auto results = sim::run_sweep(config, scenario, cases, o);
    const nlohmann::json agg = sim::aggregate(results);
    const std::string table = sim::markdown_table(agg);
    std::cerr << "\n" << table;
    if (!markdown.empty()) {
        std::ofstream md(markdown);
        md << table;
        if (!md) throw std::runtime_error(markdown + ": cannot write the table");
    }
    print_last_line(agg);
    return 0;
}

int cmd_tune(const std::string& config_path, const std::string& scenario_path,
             const std::string& input, double sigmas, double margin) {
    common::Config config = common::load_config(config_path, g_overrides);
    const double configured = config.engine.threshold;
    // No alarm may end MONITORING while Φ is being measured.
    config.engine.threshold = -std::numeric_limits<double>::max();
    sim::ThresholdTuner tuner;
    sim::RunOptions o;
    o.on_estimate = [&](const core::Estimate& e) { tuner.add(e); };
    std::string source;
    if (!input.empty()) {
        sim::run_replay(config, input, o);
        source = input;
    } else {
        plant::Scenario scenario = common::load_scenario(scenario_path, config);
        if (!scenario.leaks.empty() || !scenario.valve_commands.empty())
            std::cerr << "leaksim tune: warning: " << scenario_path
                      << " opens leaks or valves; tune on leak-free data\n";
        Progress progress("leaksim tune");
        o.progress = [&](double f) { progress.show(f); };
        sim::run_scenario(config, scenario, o);
        source = scenario_path;
    }
    if (tuner.samples() < 2) {
        std::cerr << "leaksim tune: " << source
                  << ": fewer than two samples in MONITORING; the data is too short for the "
                     "configured start-up\n";
        return 2;
    }
    std::cout << tuner.snippet({sigmas, margin}, source, configured);
    return 0;
}

int cmd_plant(const std::string& config_path, const std::string& scenario_path,
              const std::string& record, double sample_s) {
    const common::Config config = common::load_config(config_path, g_overrides);
    const plant::Scenario scenario = common::load_scenario(scenario_path, config);
    const auto start = std::chrono::steady_clock::now();
    plant::Plant p(scenario.plant ? *scenario.plant : common::configured_plant(config), scenario);
    std::ofstream out(record);
    if (!out) throw std::runtime_error(record + ": cannot open for writing");
    out << "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,leak_flow_m3s,pump_speed,mean_friction\n";
    const double step = sample_s > 0 ? sample_s : p.step_s();
    long steps = 0;
    char line[256];
    auto write = [&] {
        const plant::Truth& t = p.truth();
        std::snprintf(line, sizeof line, "%.9f,%.12e,%.12e,%.9f,%.9f,%.12e,%.6f,%.8f\n", t.t_s,
                      t.q_in_m3s, t.q_out_m3s, t.h_in_m, t.h_out_m, t.leak_flow_m3s, t.pump_speed,
                      t.mean_friction);
        out << line;
    };
    write();
    const double fine_before = p.time_s();
    while (p.time_s() + 1e-9 < scenario.duration_s) {
        p.advance(step);
        write();
    }
    steps = std::lround((p.time_s() - fine_before) / p.step_s());
    out.close();
    if (!out) throw std::runtime_error(record + ": cannot write (disk full?)");
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    print_last_line({{"reaches", p.reaches()},
                     {"dt_s", p.step_s()},
                     {"steps", steps},
                     {"sample_s", step},
                     {"simulated_s", p.time_s()},
                     {"wall_s", wall}});
    return 0;
}

}  // namespace

static int leaksim_main(int argc, char** argv) {
    CLI::App app{"leaksim: the leakd detector offline, on the simulated plant or a recording"};
    app.require_subcommand(1);
    std::string config, scenario, input, record, events, positions, leaks, markdown;
    std::string driver = "replay";
    long cycles = 0;
    std::uint64_t seed = 0;
    int seeds = 1, jobs = 1;
    double sigmas = 6.0, margin = 2.0, sample_s = 0.0;
    std::string recording, out, summary = "json";
    double from_s = 0.0, to_s = 0.0, shift_s = 0.0, head_scale = 1.0, flow_scale = 1.0;
    double head_span = sim::default_recording_head_span_m;
    bool loop = false;

    auto* run = app.add_subcommand("run", "run a scenario against the simulated plant");
    run->add_option("--config", config, "configuration YAML")->required()->check(CLI::ExistingFile);
    run->add_option("--set", g_overrides,
                    "override a configuration value: dotted.key=value (repeatable)");
    run->add_option("--scenario", scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
    auto* seed_opt = run->add_option("--seed", seed, "seed (overrides the scenario's)");
    run->add_option("--record", record, "write every cycle to this CSV");
    run->add_option("--events", events, "write the events to this NDJSON file");

    auto* replay = app.add_subcommand("replay", "run the detector on a recording");
    replay->add_option("--config", config, "configuration YAML")
        ->required()
        ->check(CLI::ExistingFile);
    replay->add_option("--set", g_overrides,
                       "override a configuration value: dotted.key=value (repeatable)");
    replay->add_option("--input", input, "recording CSV (the replay driver; sim: the scenario)")
        ->check(CLI::ExistingFile);
    replay->add_option("--driver", driver, "the driver to run on: " + driver_names())
        ->capture_default_str();
    replay->add_option("--cycles", cycles, "stop after this many cycles (0: when the input ends)")
        ->check(CLI::NonNegativeNumber);
    replay->add_option("--record", record, "write every cycle to this CSV");
    replay->add_option("--events", events, "write the events to this NDJSON file");
    bool resample = false;
    replay->add_flag("--resample", resample,
                     "play a recording of another sample period on the configured one's grid "
                     "(the same as --set daq.replay.resample=true)");

    auto* sweep = app.add_subcommand("sweep", "many leaks, several seeds, in parallel");
    sweep->add_option("--config", config, "configuration YAML")
        ->required()
        ->check(CLI::ExistingFile);
    sweep->add_option("--set", g_overrides,
                      "override a configuration value: dotted.key=value (repeatable)");
    sweep->add_option("--scenario", scenario, "scenario YAML with one leak (the template)")
        ->required()
        ->check(CLI::ExistingFile);
    sweep->add_option("--seeds", seeds, "seeds per case")->required()->check(CLI::Range(1, 100000));
    sweep->add_option("--positions", positions, "leak positions, m (equivalent), e.g. 10,20,42");
    sweep->add_option("--leaks", leaks, "leak sizes: m3/s or % of the flow, e.g. 1%,2%,1e-4");
    sweep->add_option("--jobs", jobs, "parallel runs")->check(CLI::Range(1, 1024));
    sweep->add_option("--markdown", markdown, "also write the table as Markdown to this file");
    auto* sw_rec = sweep->add_option("--recording", recording,
                                     "impose each case on this real leak-free recording CSV, the "
                                     "seed choosing its circular shift");
    sw_rec->check(CLI::ExistingFile);
    auto* sw_from = sweep->add_option("--from", from_s, "use the recording from this time, s");
    auto* sw_to = sweep->add_option("--to", to_s, "use the recording up to this time, s");
    auto* sw_head = sweep->add_option("--head-scale", head_scale,
                                      "K of h = h_plant + K (h_real - mean) (default: spans)");
    auto* sw_span = sweep->add_option("--recording-head-span-m", head_span,
                                      "assumed span of the recording's head transmitters, m");
    auto* sw_flow = sweep->add_option("--flow-scale", flow_scale,
                                      "factor on the flows after normalising by mean q_in");
    auto* sw_loop = sweep->add_flag("--loop", loop,
                                    "repeat the recording to fill a longer scenario (else the "
                                    "scenario is cut to the recording's length)");
    for (auto* opt : {sw_from, sw_to, sw_head, sw_span, sw_flow, sw_loop})
        opt->needs(sw_rec);
    sw_head->excludes(sw_span);

    auto* impose = app.add_subcommand(
        "impose", "impose a simulated leak on a real leak-free recording and detect it");
    impose->add_option("--config", config, "configuration YAML")
        ->required()
        ->check(CLI::ExistingFile);
    impose->add_option("--set", g_overrides,
                       "override a configuration value: dotted.key=value (repeatable)");
    impose->add_option("--scenario", scenario, "scenario YAML: the plant, the leak and its time")
        ->required()
        ->check(CLI::ExistingFile);
    impose->add_option("--recording", recording, "real leak-free recording CSV")
        ->required()
        ->check(CLI::ExistingFile);
    auto* im_from = impose->add_option("--from", from_s, "use the recording from this time, s");
    auto* im_to = impose->add_option("--to", to_s, "use the recording up to this time, s");
    impose->add_option("--shift", shift_s, "shift the recording circularly by this many seconds");
    impose->add_flag("--loop", loop,
                     "repeat the recording to fill a longer scenario (else the scenario is cut "
                     "to the recording's length)");
    auto* im_head = impose->add_option("--head-scale", head_scale,
                                       "K of h = h_plant + K (h_real - mean) (default: spans)");
    auto* im_span = impose->add_option("--recording-head-span-m", head_span,
                                       "assumed span of the recording's head transmitters, m "
                                       "(default 142.7: 1.4 MPa)");
    im_head->excludes(im_span);
    impose->add_option("--flow-scale", flow_scale,
                       "factor on the flows after normalising by mean q_in (default 1)");
    impose->add_option("--out", out,
                       "write the imposed data as a replay CSV instead of running the detector");
    auto* im_record = impose->add_option("--record", record, "write every cycle to this CSV");
    auto* im_events =
        impose->add_option("--events", events, "write the events to this NDJSON file");
    auto* im_out = impose->get_option("--out");
    im_record->excludes(im_out);
    im_events->excludes(im_out);
    impose->add_option("--summary", summary, "the summary as one JSON line (json) or as text")
        ->check(CLI::IsMember({"json", "text"}));

    auto* tune = app.add_subcommand("tune", "recommend the threshold a from leak-free data");
    tune->add_option("--config", config, "configuration YAML")
        ->required()
        ->check(CLI::ExistingFile);
    tune->add_option("--set", g_overrides,
                     "override a configuration value: dotted.key=value (repeatable)");
    auto* tune_scn = tune->add_option("--scenario", scenario, "leak-free scenario YAML")
                         ->check(CLI::ExistingFile);
    auto* tune_in =
        tune->add_option("--input", input, "leak-free recording CSV")->check(CLI::ExistingFile);
    tune_scn->excludes(tune_in);
    bool tune_resample = false;
    tune->add_flag("--resample", tune_resample,
                   "with --input: play a recording of another sample period on the configured "
                   "one's grid (the same as --set daq.replay.resample=true)")
        ->needs(tune_in);
    tune->add_option("--sigmas", sigmas, "|a| ≥ this many std of Phi")->check(CLI::PositiveNumber);
    tune->add_option("--margin", margin, "|a| ≥ this times the deepest dip of Phi")
        ->check(CLI::PositiveNumber);

    auto* plantcmd = app.add_subcommand("plant", "run the simulated plant alone, record its truth");
    plantcmd->add_option("--config", config, "configuration YAML")
        ->required()
        ->check(CLI::ExistingFile);
    plantcmd->add_option("--set", g_overrides,
                         "override a configuration value: dotted.key=value (repeatable)");
    plantcmd->add_option("--scenario", scenario, "scenario YAML")
        ->required()
        ->check(CLI::ExistingFile);
    plantcmd->add_option("--record", record, "CSV to write")->required();
    plantcmd
        ->add_option("--sample-s", sample_s, "record every S seconds (default: every plant step)")
        ->check(CLI::PositiveNumber);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    try {
        if (*run)
            return cmd_run(config, scenario, *seed_opt ? std::optional(seed) : std::nullopt, record,
                           events);
        if (*replay) {
            if (resample) g_overrides.emplace_back("daq.replay.resample=true");
            return cmd_replay(config, driver, input, cycles, record, events);
        }
        auto impose_options = [&](CLI::Option* from, CLI::Option* to, CLI::Option* head) {
            sim::ImposeOptions io;
            io.recording = recording;
            if (from->count() > 0) io.from_s = from_s;
            if (to->count() > 0) io.to_s = to_s;
            io.shift_s = shift_s;
            if (head->count() > 0) io.head_scale = head_scale;
            io.recording_head_span_m = head_span;
            io.flow_scale = flow_scale;
            io.loop = loop;
            return io;
        };
        if (*sweep)
            return cmd_sweep(config, scenario, seeds, positions, leaks, jobs, markdown,
                             sw_rec->count() > 0
                                 ? std::optional(impose_options(sw_from, sw_to, sw_head))
                                 : std::nullopt);
        if (*impose)
            return cmd_impose(config, scenario, impose_options(im_from, im_to, im_head), out,
                              record, events, summary);
        if (*tune) {
            if (scenario.empty() && input.empty()) {
                std::cerr << "leaksim tune: give --scenario or --input\n";
                return 2;
            }
            if (tune_resample) g_overrides.emplace_back("daq.replay.resample=true");
            return cmd_tune(config, scenario, input, sigmas, margin);
        }
        if (*plantcmd) return cmd_plant(config, scenario, record, sample_s);
    } catch (const common::ConfigError& e) {
        std::cerr << "leaksim: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "leaksim: " << e.what() << "\n";
        return 2;
    }
    return 2;
}

int main(int argc, char** argv) {
    // Every error is reported inside; this only keeps an unexpected one from ending the
    // process without a message.
    try {
        leakd::hal::register_linked_drivers();
        return leaksim_main(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "leaksim: %s\n", e.what());
    } catch (...) {
        std::fprintf(stderr, "leaksim: unexpected error\n");
    }
    return 2;
}
