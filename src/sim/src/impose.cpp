#include "leakd/sim/impose.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "leakd/config/config_error.hpp"
#include "leakd/hal/daq.hpp"
#include "leakd/plant/plant.hpp"
#include "leakd/recording/recording_reader.hpp"
#include "leakd/scenario/scenario.hpp"

namespace leakd::sim {
namespace {

std::string num(double v) {
    std::ostringstream s;
    s.precision(9);
    s << v;
    return s.str();
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.remove_suffix(1);
    if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
    return s;
}

/// The period the recording reader will measure from the file's first rows, so that it accepts
/// a real recording of any period (it checks the period against the one it is given).
/// `fallback` when the first rows cannot be read: the reader then reports what is wrong.
double first_rows_period(const std::string& path, double fallback) {
    std::ifstream in(path, std::ios::binary);
    std::string line;
    if (!in || !std::getline(in, line)) return fallback;
    std::string_view header(line);
    if (header.starts_with("\xEF\xBB\xBF")) header.remove_prefix(3);
    std::size_t column = std::string_view::npos;
    for (std::size_t start = 0, col = 0;; ++col) {
        const std::size_t comma = header.find(',', start);
        const std::string_view name = trim(header.substr(
            start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
        if (name == "t_s" && column == std::string_view::npos) column = col;
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    if (column == std::string_view::npos) return fallback;
    std::vector<double> t;
    while (t.size() < common::RecordingReader::lookahead && std::getline(in, line)) {
        const std::string_view row = trim(line);
        if (row.empty()) continue;
        std::size_t start = 0;
        for (std::size_t col = 0; col < column && start != std::string_view::npos; ++col) {
            const std::size_t comma = row.find(',', start);
            start = comma == std::string_view::npos ? comma : comma + 1;
        }
        if (start == std::string_view::npos) break;
        const std::size_t comma = row.find(',', start);
        const std::string_view cell = trim(row.substr(
            start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
        double v = 0.0;
        const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
        if (cell.empty() || ec != std::errc() || ptr != cell.data() + cell.size()) break;
        t.push_back(v);
    }
    if (t.size() < 2) return fallback;
    const double p = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    return p > 0.0 && std::isfinite(p) ? p : fallback;
}

/// Where `leaks[i].t_s` (or another key of a list item) is in the scenario file; only the file
/// when it cannot be found.
common::SourceLocation locate(const std::string& path, const char* list, std::size_t index,
                              const char* key) {
    common::SourceLocation where{path, 0, 0};
    if (path.empty()) return where;
    try {
        const YAML::Node root = YAML::LoadFile(path);
        const YAML::Node item = root[list][index];
        const YAML::Node node = item[key] ? item[key] : item;
        const YAML::Mark mark = node.Mark();
        if (mark.line >= 0) {
            where.line = mark.line + 1;
            where.column = mark.column + 1;
        }
    } catch (const std::exception&) {
        // The loader read it; a location is a courtesy.
    }
    return where;
}

/// The rows of ImposedData through the Daq interface, as ReplayDaq delivers a recording's:
/// engineering values, the sample's own time, the recorded status (the HAL's verdicts only).
class MemoryReplayDaq final : public hal::Daq {
  public:
    explicit MemoryReplayDaq(const ImposedData& data) : data_(data) {}
    [[nodiscard]] std::string_view driver() const noexcept override { return "replay"; }
    void configure() override { next_ = 0; }
    void activate(const hal::OutputFrame& /*safe*/) override {}
    void deactivate(const hal::OutputFrame& /*safe*/) noexcept override {}
    hal::IoResult read(hal::InputFrame& in) noexcept override {
        if (next_ >= data_.rows()) return {hal::IoStatus::failed, ENODATA};
        in.engineering = true;
        in.t_s = data_.t_s[next_];
        for (std::size_t c = 0; c < hal::input_count; ++c) {
            in.values[c] = data_.values[c][next_];
            in.status[c] =
                data_.status.empty() ? core::ChannelStatus::ok : replayed(data_.status[next_][c]);
        }
        in.counts = {};
        in.volts = {};
        ++next_;
        return {};
    }
    hal::IoResult write(const hal::OutputFrame& /*out*/) noexcept override { return {}; }
    bool reopen() override { return false; }
    [[nodiscard]] std::string last_error() const override { return "imposed data: no more rows"; }
    [[nodiscard]] bool exhausted() const noexcept override { return next_ >= data_.rows(); }

  private:
    /// As ReplayDaq: the HAL's own verdicts are replayed, the engine's come again from the
    /// values.
    static core::ChannelStatus replayed(core::ChannelStatus s) noexcept {
        switch (s) {
            case core::ChannelStatus::saturated:
            case core::ChannelStatus::open_loop:
            case core::ChannelStatus::short_circuit:
            case core::ChannelStatus::daq_error:
            case core::ChannelStatus::not_finite:
                return s;
            default:
                return core::ChannelStatus::ok;
        }
    }
    const ImposedData& data_;
    std::size_t next_ = 0;
};

}  // namespace

double exact_mean(const std::vector<double>& v) {
    if (v.empty()) return std::nan("");
    double s = 0.0;
    for (double x : v)
        s += x - v.front();
    return v.front() + s / static_cast<double>(v.size());
}

RealRecording read_real_recording(const std::string& path, std::optional<double> from_s,
                                  std::optional<double> to_s) {
    if (from_s && to_s && !(*from_s < *to_s))
        throw common::ConfigError({path, 0, 0}, "--from",
                                  num(*from_s) + " s is not before --to " + num(*to_s) + " s");
    // Any period: the reader checks the one it is given against the file's first rows.
    common::RecordingReader reader(path, first_rows_period(path, 1.0));
    RealRecording r;
    r.path = path;
    common::RecordingRow row;
    double first = NAN, last = NAN;
    const bool status = reader.has_status();
    while (reader.next(row)) {
        if (std::isnan(first)) first = row.t_s;
        last = row.t_s;
        if (from_s && row.t_s < *from_s) continue;
        if (to_s && row.t_s > *to_s) continue;
        if (r.t_s.empty()) r.from_s = row.t_s;
        r.to_s = row.t_s;
        r.t_s.push_back(row.t_s - r.from_s);
        r.values[0].push_back(row.q_in_m3s);
        r.values[1].push_back(row.q_out_m3s);
        r.values[2].push_back(row.h_in_m);
        r.values[3].push_back(row.h_out_m);
        if (status) r.status.push_back(row.status);
    }
    if (r.rows() < 2) {
        const std::string span =
            std::isnan(first) ? std::string("the file has no rows")
                              : "its rows run from " + num(first) + " to " + num(last) + " s";
        const char* key = from_s ? "--from" : (to_s ? "--to" : "");
        std::string message = std::to_string(r.rows()) + " row" + (r.rows() == 1 ? "" : "s");
        if (from_s || to_s)
            message += " between " + (from_s ? num(*from_s) : std::string("the start")) + " and " +
                       (to_s ? num(*to_s) : std::string("the end")) + " s";
        throw common::ConfigError(
            {path, 0, 0}, key,
            message + " (" + span + "): at least two rows are needed to impose a leak on");
    }
    r.period_s = r.t_s.back() / static_cast<double>(r.rows() - 1);
    return r;
}

std::vector<std::size_t> resample_nearest(const RealRecording& real, double dt, double shift_s,
                                          std::size_t n) {
    const std::size_t m = real.rows();
    if (m == 0) throw std::invalid_argument("resample_nearest: an empty recording");
    const double turn = real.turn_s();
    std::vector<std::size_t> idx(n, 0);
    if (!(turn > 0.0)) return idx;  // one row: it, always
    const double span = real.t_s.back();
    double shift = std::fmod(shift_s, turn);
    if (shift < 0.0) shift += turn;
    for (std::size_t k = 0; k < n; ++k) {
        double u = std::fmod(static_cast<double>(k) * dt + shift, turn);
        if (u < 0.0) u += turn;
        if (u > span) u = turn - u;  // on the way back
        const auto it = std::lower_bound(real.t_s.begin(), real.t_s.end(), u);
        const auto i = static_cast<std::size_t>(it - real.t_s.begin());
        if (i == 0) {
            idx[k] = 0;
        } else if (i == m) {
            idx[k] = m - 1;
        } else {
            idx[k] = u - real.t_s[i - 1] <= real.t_s[i] - u ? i - 1 : i;
        }
    }
    return idx;
}

PlantSeries run_noise_free(const common::Config& config, const plant::Scenario& scenario,
                           std::size_t samples, const std::function<void(double)>& progress) {
    const plant::PlantConfig pc =
        scenario.plant ? *scenario.plant : common::configured_plant(config);
    plant::Plant p(pc, scenario);
    const double dt = config.engine.sample_period_s;
    // The outputs' safe openings, as the loop's activate() writes them.
    std::vector<std::size_t> out_valve;
    for (const auto& o : config.daq.outputs) {
        const auto idx = p.valve_index(o.valve);
        if (!idx)
            throw std::runtime_error("daq.outputs: output drives valve '" + o.valve +
                                     "', which the plant does not have");
        out_valve.push_back(*idx);
        p.command_valve(*idx, o.safe_open_percent);
    }
    PlantSeries s;
    for (auto& v : s.values)
        v.reserve(samples);
    std::size_t next_command = 0;
    const std::size_t progress_every =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(60.0 / dt)));
    for (std::size_t k = 0; k < samples; ++k) {
        if (k > 0) p.advance(dt);  // as SimDaq: one sample period per read, the first at 0
        const plant::Truth& t = p.truth();
        s.values[0].push_back(t.q_in_m3s);
        s.values[1].push_back(t.q_out_m3s);
        s.values[2].push_back(t.h_in_m);
        s.values[3].push_back(t.h_out_m);
        // An operator's command due by k·Δt is written by `leaksim run`'s cycle k, so reaches
        // the plant at the next read, plant time (k + 1)·Δt.
        const double now = static_cast<double>(k) * dt;
        while (next_command < scenario.valve_commands.size() &&
               scenario.valve_commands[next_command].t_s <= now + 1e-9) {
            const auto& c = scenario.valve_commands[next_command++];
            bool driven = false;
            for (std::size_t i = 0; i < out_valve.size(); ++i) {
                if (config.daq.outputs[i].valve != c.valve) continue;
                p.command_valve(out_valve[i], c.open_percent);
                driven = true;
            }
            if (!driven)
                throw std::runtime_error("scenario valve command: no analog output drives valve '" +
                                         c.valve + "' (daq.outputs)");
        }
        if (progress && k % progress_every == 0)
            progress(static_cast<double>(k) / static_cast<double>(samples));
    }
    s.truth = leak_truth(p, scenario);
    return s;
}

Imposer::Imposer(const common::Config& config, const plant::Scenario& scenario,
                 const std::string& scenario_path, const ImposeOptions& options,
                 const std::function<void(double)>& progress)
    : config_(config),
      options_(options),
      scenario_path_(scenario_path),
      scenario_duration_s_(scenario.duration_s),
      scenario_(scenario) {
    if (!std::isfinite(options.shift_s))
        throw common::ConfigError({}, "--shift", "the shift must be a finite number of seconds");
    if (!(options.flow_scale > 0.0) || !std::isfinite(options.flow_scale))
        throw common::ConfigError({}, "--flow-scale",
                                  num(options.flow_scale) + " is not a positive factor");
    if (options.head_scale &&
        (!(*options.head_scale >= 0.0) || !std::isfinite(*options.head_scale)))
        throw common::ConfigError({}, "--head-scale",
                                  num(*options.head_scale) + " is not a factor ≥ 0");
    if (!options.head_scale &&
        (!(options.recording_head_span_m > 0.0) || !std::isfinite(options.recording_head_span_m)))
        throw common::ConfigError({}, "--recording-head-span-m",
                                  num(options.recording_head_span_m) + " m is not a positive span");
    if (!scenario.faults.empty())
        throw common::ConfigError(
            locate(scenario_path, "faults", 0, "t_s"), "faults[0]",
            "the scenario injects sensor faults; imposed data has the real recording's "
            "instruments, which the plant's faults cannot act on: remove the faults");

    real_ = read_real_recording(options.recording, options.from_s, options.to_s);
    if (const double q = exact_mean(real_.values[0]); !(q > 0.0))
        throw common::ConfigError(
            {options.recording, 0, 0}, "q_in_m3s",
            "the mean inlet flow of the rows kept is " + num(q) +
                " m3/s: the flows are scaled by it, so it must be positive (a recording of a "
                "flowing pipe)");
    const double dt = config.engine.sample_period_s;
    const double length = real_.length_s();
    scenario_.duration_s =
        options.loop ? scenario.duration_s : std::min(scenario.duration_s, length);
    const std::string cropped =
        options.recording + " " +
        (options.from_s || options.to_s
             ? "cropped to " + num(real_.from_s) + "–" + num(real_.to_s) + " s"
             : std::string("in full"));
    const std::string cut =
        options.loop ? "the scenario's " + num(scenario.duration_s) + " s on the recording's " +
                           num(length) + " s repeated (" + cropped + ")"
        : scenario_.duration_s < scenario.duration_s
            ? "the scenario's " + num(scenario.duration_s) + " s are cut to the recording's " +
                  num(length) + " s (" + cropped + ")"
            : "the scenario lasts " + num(scenario.duration_s) + " s";
    for (std::size_t i = 0; i < scenario_.leaks.size(); ++i) {
        if (scenario_.leaks[i].t_s < scenario_.duration_s) continue;
        throw common::ConfigError(locate(scenario_path, "leaks", i, "t_s"),
                                  "leaks[" + std::to_string(i) + "].t_s",
                                  "the leak starts at " + num(scenario_.leaks[i].t_s) +
                                      " s, not before the end of the data: " + cut +
                                      "; start the leak earlier or crop less");
    }
    for (std::size_t i = 0; i < scenario_.valve_commands.size(); ++i) {
        if (scenario_.valve_commands[i].t_s < scenario_.duration_s) continue;
        throw common::ConfigError(locate(scenario_path, "valve_commands", i, "t_s"),
                                  "valve_commands[" + std::to_string(i) + "].t_s",
                                  "the command comes at " + num(scenario_.valve_commands[i].t_s) +
                                      " s, not before the end of the data: " + cut);
    }
    samples_ = static_cast<std::size_t>(std::floor(scenario_.duration_s / dt + 1e-9));
    if (samples_ < 2)
        throw common::ConfigError({options.recording, 0, 0}, "",
                                  "the data is " + num(scenario_.duration_s) +
                                      " s long, less than two of the detector's samples (" +
                                      num(dt) + " s)");
    if (options.head_scale) {
        head_scale_ = *options.head_scale;
    } else {
        const auto& h = config.daq.input(core::Channel::h_in);
        head_scale_ = (h.at_20ma - h.at_4ma) / options.recording_head_span_m;
    }
    plant::Scenario leak_free = scenario_;
    leak_free.leaks.clear();
    leak_free.valve_commands.clear();
    no_leak_ = run_noise_free(config, leak_free, samples_, progress);
}

ImposedData Imposer::impose(const plant::Scenario& with_leaks, double shift_s,
                            const std::function<void(double)>& progress) const {
    plant::Scenario s = with_leaks;
    s.duration_s = scenario_.duration_s;
    s.faults.clear();
    for (std::size_t i = 0; i < s.leaks.size(); ++i)
        if (!(s.leaks[i].t_s < s.duration_s))
            throw common::ConfigError(
                {scenario_path_, 0, 0}, "leaks[" + std::to_string(i) + "].t_s",
                "the leak starts at " + num(s.leaks[i].t_s) +
                    " s, not before the end of the data at " + num(s.duration_s) + " s");
    return compose(run_noise_free(config_, s, samples_, progress), shift_s);
}

ImposedData Imposer::compose(const PlantSeries& leak, double shift_s) const {
    const std::size_t n = samples_;
    for (std::size_t c = 0; c < core::channel_count; ++c)
        if (leak.values[c].size() != n)
            throw std::invalid_argument("Imposer::compose: the leak run has " +
                                        std::to_string(leak.values[c].size()) + " samples, not " +
                                        std::to_string(n));
    const double dt = config_.engine.sample_period_s;
    const std::vector<std::size_t> idx = resample_nearest(real_, dt, shift_s, n);
    std::array<std::vector<double>, core::channel_count> r;
    for (std::size_t c = 0; c < core::channel_count; ++c) {
        r[c].resize(n);
        for (std::size_t k = 0; k < n; ++k)
            r[c][k] = real_.values[c][idx[k]];
    }
    std::array<double, core::channel_count> mean{};
    for (std::size_t c = 0; c < core::channel_count; ++c)
        mean[c] = exact_mean(r[c]);
    if (!(mean[0] > 0.0))
        throw common::ConfigError(
            {options_.recording, 0, 0}, "q_in_m3s",
            "the mean inlet flow of the rows used is " + num(mean[0]) +
                " m3/s: the flows are scaled by it, so it must be positive (a recording of a "
                "flowing pipe)");

    ImposedData d;
    d.t_s.resize(n);
    for (auto& v : d.values)
        v.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        d.t_s[k] = static_cast<double>(k) * dt;  // the plant's sample k is at k·Δt (run_noise_free)
        for (std::size_t c = 0; c < 2; ++c) {
            // q = q_plant · q_real / mean(q_in,real) · flow_scale, plus the leak's effect.
            const double plant = no_leak_.values[c][k];
            const double base = plant * (r[c][k] / mean[0]) * options_.flow_scale;
            d.values[c][k] = leak.values[c][k] + (base - plant);
        }
        for (std::size_t c = 2; c < core::channel_count; ++c) {
            // h = h_plant + K·(h_real − mean(h_real)), plus the leak's effect.
            const double plant = no_leak_.values[c][k];
            const double base = plant + head_scale_ * (r[c][k] - mean[c]);
            d.values[c][k] = leak.values[c][k] + (base - plant);
        }
    }
    if (!real_.status.empty()) {
        d.status.resize(n);
        for (std::size_t k = 0; k < n; ++k)
            d.status[k] = real_.status[idx[k]];
    }
    d.truth = leak.truth;
    ImposedSource& src = d.source;
    src.recording = options_.recording;
    src.from_s = real_.from_s;
    src.to_s = real_.to_s;
    src.rows = real_.rows();
    src.period_s = real_.period_s;
    src.length_s = real_.length_s();
    src.shift_s = std::fmod(shift_s, real_.turn_s());
    if (src.shift_s < 0.0) src.shift_s += real_.turn_s();
    src.head_scale = head_scale_;
    src.recording_head_span_m = options_.head_scale ? 0.0 : options_.recording_head_span_m;
    src.flow_scale = options_.flow_scale;
    src.real_mean = mean;
    src.scenario_duration_s = scenario_duration_s_;
    src.duration_s = scenario_.duration_s;
    return d;
}

void write_replay_csv(const ImposedData& data, const std::string& path) {
    std::ofstream out(path, std::ios::out | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    const bool status = !data.status.empty();
    out << "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m";
    if (status) {
        for (const char* c : common::RecordingReader::status_columns)
            out << ',' << c;
    }
    out << '\n';
    char line[256];
    for (std::size_t k = 0; k < data.rows(); ++k) {
        std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g", data.t_s[k],
                      data.values[0][k], data.values[1][k], data.values[2][k], data.values[3][k]);
        out << line;
        if (status) {
            for (const auto s : data.status[k])
                out << ',' << core::status_name(s);
        }
        out << '\n';
    }
    out.close();
    if (!out) throw std::runtime_error(path + ": cannot write (disk full?)");
}

RunSummary run_imposed(const common::Config& config, const ImposedData& data,
                       const RunOptions& options) {
    MemoryReplayDaq daq(data);
    RunOptions o = options;
    o.expected_samples = static_cast<long>(data.rows());
    RunSummary s = run_replay(config, daq, o);
    score(s, data.truth);
    s.imposed = data.source;
    return s;
}

}  // namespace leakd::sim
