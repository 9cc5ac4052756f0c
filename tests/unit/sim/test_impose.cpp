// `leaksim impose`: a simulated leak imposed on a real leak-free recording (src/sim/impose.hpp,
// docs/leaksim.md). The composition on synthetic recordings whose answer is known exactly, the
// resampling, the shift, the errors a user can make, and one leak on a real bench run.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "leakd/config/config.hpp"
#include "leakd/plant/plant.hpp"
#include "leakd/recording/recording_reader.hpp"
#include "leakd/scenario/scenario.hpp"
#include "leakd/sim/impose.hpp"
#include "leakd/sim/scenario_run.hpp"

using namespace leakd;
namespace fs = std::filesystem;

namespace {

const std::string source_dir = LEAKD_SOURCE_DIR;
const std::string run2 = source_dir + "/tests/data/whut-bench/run2-2pumps.csv";
const std::string leak_at_450s = source_dir + "/tests/data/whut-bench/leak-at-450s.yaml";

const common::Config& config() {
    static const common::Config c = common::load_config(source_dir + "/config/prototype-sim.yaml");
    return c;
}

/// This process's temporary directory, removed when the tests end.
fs::path temp_root() {
    return fs::temp_directory_path() / ("leakd-test-impose-" + std::to_string(::getpid()));
}

class RemoveTempRoot : public ::testing::Environment {
  public:
    void TearDown() override {
        std::error_code ignored;
        fs::remove_all(temp_root(), ignored);
    }
};
[[maybe_unused]] ::testing::Environment* const remove_temp_root =
    ::testing::AddGlobalTestEnvironment(new RemoveTempRoot);

/// A file in this test's own temporary directory.
std::string temp_path(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path dir = temp_root() / (std::string(info->test_suite_name()) + "." + info->name());
    fs::create_directories(dir);
    return (dir / name).string();
}

std::string write_file(const std::string& name, const std::string& text) {
    const std::string path = temp_path(name);
    std::ofstream(path) << text;
    return path;
}

/// A recording of constants at 0.1 s.
std::string constant_recording(double seconds, double q_in, double q_out, double h_in,
                               double h_out) {
    std::string text = "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m\n";
    char line[128];
    const int rows = static_cast<int>(std::lround(seconds / 0.1));
    for (int i = 0; i < rows; ++i) {
        std::snprintf(line, sizeof line, "%.3f,%.9g,%.9g,%.9g,%.9g\n", 0.1 * i, q_in, q_out, h_in,
                      h_out);
        text += line;
    }
    return write_file("constant.csv", text);
}

/// A 2 % leak at 42 m from `leak_s`, the pump steady: `duration_s` in all.
plant::Scenario leak_scenario(double duration_s, double leak_s) {
    const std::string text =
        "duration_s: " + std::to_string(duration_s) +
        "\nseed: 1\npump:\n  - {t_s: 0, speed: 0.86}\nleaks:\n  - {t_s: " + std::to_string(leak_s) +
        ", position_m: 42.0, flow_m3s: 1.0e-4, opening_s: 30}\n";
    return common::parse_scenario(text, "test-scenario", config());
}

sim::ImposeOptions options(const std::string& recording) {
    sim::ImposeOptions o;
    o.recording = recording;
    return o;
}

std::size_t count_lines(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::size_t n = 0;
    while (std::getline(in, line))
        ++n;
    return n;
}

TEST(Impose, ConstantRecordingGivesThePlantsLeakRunExactly) {
    // Equal meters, constant heads: nothing of the real data is left but the plant's leak run.
    const std::string rec = constant_recording(200.0, 3.2e-4, 3.2e-4, 38.0402, 37.4610);
    const plant::Scenario scenario = leak_scenario(150.0, 60.0);
    for (const double shift : {0.0, 37.3}) {
        const sim::Imposer imposer(config(), scenario, "", options(rec));
        const sim::ImposedData d = imposer.impose(imposer.scenario(), shift);
        const double dt = config().engine.sample_period_s;
        const auto n = static_cast<std::size_t>(std::floor(150.0 / dt + 1e-9));
        ASSERT_EQ(d.rows(), n);

        // The plant, noise-free, on its own: its Truth every sample period from 0.
        plant::Plant p(*scenario.plant, scenario);
        for (std::size_t k = 0; k < n; ++k) {
            if (k > 0) p.advance(dt);
            const plant::Truth& t = p.truth();
            ASSERT_EQ(d.values[0][k], t.q_in_m3s) << k;
            ASSERT_EQ(d.values[1][k], t.q_out_m3s) << k;
            ASSERT_EQ(d.values[2][k], t.h_in_m) << k;
            ASSERT_EQ(d.values[3][k], t.h_out_m) << k;
            // Stamped with the plant's time, as SimDaq's samples are in `leaksim run`.
            ASSERT_DOUBLE_EQ(d.t_s[k], static_cast<double>(k) * dt);
        }
        ASSERT_TRUE(d.truth);
        EXPECT_DOUBLE_EQ(d.truth->leak_start_s, 60.0);
        EXPECT_DOUBLE_EQ(d.truth->position_m, 42.5);  // the node nearest to 42 m (Δz 1.25 m)
        EXPECT_FALSE(d.source.duration_cut());
    }
}

TEST(Impose, LeakEffectIsZeroBeforeTheOnset) {
    const plant::Scenario scenario = leak_scenario(200.0, 100.0);
    const double dt = config().engine.sample_period_s;
    const auto n = static_cast<std::size_t>(std::floor(200.0 / dt + 1e-9));
    plant::Scenario leak_free = scenario;
    leak_free.leaks.clear();
    const sim::PlantSeries with = sim::run_noise_free(config(), scenario, n);
    const sim::PlantSeries without = sim::run_noise_free(config(), leak_free, n);
    ASSERT_FALSE(without.truth);
    std::size_t before = 0;
    double largest_after = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const double t = static_cast<double>(k) * dt;  // plant time
        for (std::size_t c = 0; c < 4; ++c) {
            const double effect = with.values[c][k] - without.values[c][k];
            if (t <= 100.0) {
                ASSERT_EQ(effect, 0.0) << "channel " << c << " at " << t << " s";
            } else if (c == 0) {
                largest_after = std::max(largest_after, std::abs(effect));
            }
        }
        if (t <= 100.0) ++before;
    }
    EXPECT_GT(before, 800u);
    EXPECT_GT(largest_after, 1e-6);  // the leak does pull the inlet flow up

    // And on real data: imposed with and without the leak, identical up to the onset.
    const sim::Imposer imposer(config(), scenario, "", options(run2));
    const sim::ImposedData a = imposer.impose(imposer.scenario(), 12.5);
    const sim::ImposedData b = imposer.impose(leak_free, 12.5);
    for (std::size_t k = 0; k < before; ++k)
        for (std::size_t c = 0; c < 4; ++c)
            ASSERT_EQ(a.values[c][k], b.values[c][k]) << "channel " << c << " sample " << k;
}

/// A recording like the bench's: a jittered period (±5 %) with doubled periods, heads in steps
/// of 0.102 m, flows in steps of 1e-7 m3/s.
std::string jittered_quantised_recording(double seconds, std::set<double>* head_levels) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> jitter(-0.05, 0.05);
    std::uniform_int_distribution<int> step(-1, 1);
    std::string text = "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m\n";
    char line[160];
    double t = 0.0;
    int h = 0, q = 0;
    for (int i = 0; t < seconds; ++i) {
        h = std::clamp(h + step(rng), -3, 3);
        q = std::clamp(q + step(rng), -20, 20);
        const double head = 38.0 + 0.102 * h;
        std::snprintf(line, sizeof line, "%.4f,%.10g,%.10g,%.6f,%.6f\n", t, 3.2e-4 + 1e-7 * q,
                      3.19e-4 - 1e-7 * q, head, head - 0.51);
        text += line;
        double p = 0.1 * (1.0 + jitter(rng));
        if (i % 37 == 36) p *= 2.0;
        t += p;
    }
    const std::string path = write_file("jittered.csv", text);
    // The levels as the file holds them (the reader's parse of the printed values).
    const sim::RealRecording r = sim::read_real_recording(path, {}, {});
    for (double v : r.values[2])
        head_levels->insert(v);
    return path;
}

TEST(Impose, NearestNeighbourOnTheRealTimeStamps) {
    std::set<double> levels;
    const std::string path = jittered_quantised_recording(120.0, &levels);
    const sim::RealRecording r = sim::read_real_recording(path, {}, {});
    const double dt = 0.118;
    const auto n = static_cast<std::size_t>(std::floor(r.length_s() / dt));
    const std::vector<std::size_t> idx = sim::resample_nearest(r, dt, 0.0, n);
    for (std::size_t k = 0; k < n; ++k) {
        const double u = static_cast<double>(k) * dt;
        std::size_t best = 0;
        double dist = std::abs(r.t_s[0] - u);
        for (std::size_t i = 1; i < r.rows(); ++i) {
            if (std::abs(r.t_s[i] - u) < dist) {
                dist = std::abs(r.t_s[i] - u);
                best = i;
            }
        }
        ASSERT_EQ(idx[k], best) << "sample " << k << " at " << u << " s";
    }
}

TEST(Impose, ResamplingKeepsTheQuantisedValues) {
    std::set<double> levels;
    const std::string path = jittered_quantised_recording(160.0, &levels);
    ASSERT_GE(levels.size(), 3u);
    const plant::Scenario scenario = leak_scenario(150.0, 60.0);
    sim::ImposeOptions o = options(path);
    o.head_scale = 0.05;
    const sim::Imposer imposer(config(), scenario, "", o);
    const sim::ImposedData d = imposer.impose(imposer.scenario(), 0.0);
    const sim::PlantSeries leak =
        sim::run_noise_free(config(), imposer.scenario(), imposer.samples());
    const double mean = d.source.real_mean[2];
    std::set<long> steps_seen;
    for (std::size_t k = 0; k < d.rows(); ++k) {
        // What the real data added, brought back to the real transmitter's scale: one of its
        // quantised readings, never a value between two of them.
        const double real = (d.values[2][k] - leak.values[2][k]) / 0.05 + mean;
        const auto nearest = levels.lower_bound(real - 1e-9);
        ASSERT_NE(nearest, levels.end()) << real;
        ASSERT_NEAR(*nearest, real, 1e-9) << "sample " << k;
        steps_seen.insert(std::lround((real - 38.0) / 0.102));
    }
    EXPECT_EQ(steps_seen.size(), levels.size());  // every level occurs, no new one
}

TEST(Impose, ShiftWrapsAroundTheRecordingPlayedForwardsAndBack) {
    // Ten rows 0.1 s apart: one turn is 0 → 0.9 s and back, 1.8 s.
    std::string text = "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m\n";
    for (int i = 0; i < 10; ++i)
        text += std::to_string(0.1 * i) + ",3.2e-4,3.2e-4," + std::to_string(38.0 + i) + ",37\n";
    const sim::RealRecording r = sim::read_real_recording(write_file("ten.csv", text), {}, {});
    ASSERT_NEAR(r.length_s(), 1.0, 1e-12);
    ASSERT_NEAR(r.turn_s(), 1.8, 1e-12);
    using V = std::vector<std::size_t>;
    // 0, 0.33, 0.66, then back: 0.99 → 0.81, 1.32 → 0.48, 1.65 → 0.15 (a tie: the earlier row)
    EXPECT_EQ(sim::resample_nearest(r, 0.33, 0.0, 6), (V{0, 3, 7, 8, 5, 1}));
    EXPECT_EQ(sim::resample_nearest(r, 0.33, 0.97, 3),
              (V{8, 5, 2}));  // 0.97 → 0.83 on the way back
    EXPECT_EQ(sim::resample_nearest(r, 0.33, -0.03, 3), (V{0, 3, 6}));  // −0.03 → 1.77 → 0.03
    EXPECT_EQ(sim::resample_nearest(r, 0.33, 1.8 + 0.33, 3),
              sim::resample_nearest(r, 0.33, 0.33, 3));
    EXPECT_EQ(sim::resample_nearest(r, 0.33, 2 * 1.8 + 0.11, 4), (V{1, 4, 8, 7}));

    // End to end: a whole turn is no shift; half a turn moves the real data by half.
    const plant::Scenario scenario = leak_scenario(100.0, 50.0);
    const sim::Imposer imposer(config(), scenario, "", options(run2));
    const double turn = imposer.recording().turn_s();
    const sim::ImposedData a = imposer.impose(imposer.scenario(), 0.0);
    const sim::ImposedData b = imposer.impose(imposer.scenario(), turn);
    const sim::ImposedData c = imposer.impose(imposer.scenario(), turn / 2);
    EXPECT_EQ(a.values, b.values);
    EXPECT_NE(a.values, c.values);
    EXPECT_NEAR(c.source.shift_s, turn / 2, 1e-9);
    EXPECT_NEAR(b.source.shift_s, 0.0, 1e-9);
}

TEST(Impose, HeadsAndFlowsScaledAsDocumented) {
    // Meters 2 % apart, the heads a step up from the mean for the second half.
    std::string text = "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m\n";
    char line[128];
    for (int i = 0; i < 2000; ++i) {
        std::snprintf(line, sizeof line, "%.1f,%.9g,%.9g,%.4f,%.4f\n", 0.1 * i, 4.0e-4, 3.92e-4,
                      i < 500 ? 50.0 : 51.0, 49.0);
        text += line;
    }
    const plant::Scenario scenario = leak_scenario(150.0, 100.0);
    sim::ImposeOptions o = options(write_file("steps.csv", text));
    o.flow_scale = 1.1;
    const sim::Imposer imposer(config(), scenario, "", o);
    // The default head scale: the plant's h_in span over the assumed real span.
    const auto& h = config().daq.input(core::Channel::h_in);
    EXPECT_DOUBLE_EQ(imposer.head_scale(), (h.at_20ma - h.at_4ma) / 142.7);
    const sim::ImposedData d = imposer.impose(imposer.scenario(), 0.0);
    const sim::PlantSeries& plant = imposer.leak_free();
    const double mean_h = d.source.real_mean[2];
    for (std::size_t k = 0; k < 840; ++k) {  // before the leak at 100 s
        EXPECT_NEAR(d.values[0][k], plant.values[0][k] * 1.1, 1e-15);
        EXPECT_NEAR(d.values[1][k], plant.values[1][k] * 0.98 * 1.1, 1e-15);
        const double real_h = static_cast<double>(k) * 0.118 < 49.95 ? 50.0 : 51.0;
        EXPECT_NEAR(d.values[2][k], plant.values[2][k] + imposer.head_scale() * (real_h - mean_h),
                    1e-12);
        EXPECT_NEAR(d.values[3][k], plant.values[3][k], 1e-12);  // constant: nothing added
    }
}

TEST(ImposeErrors, MissingRecording) {
    const plant::Scenario scenario = leak_scenario(100.0, 50.0);
    try {
        const sim::Imposer imposer(config(), scenario, "", options("/nonexistent/real.csv"));
        FAIL() << "no error";
    } catch (const common::RecordingError& e) {
        EXPECT_EQ(e.where().file, "/nonexistent/real.csv");
        EXPECT_NE(std::string(e.what()).find("cannot open the file"), std::string::npos)
            << e.what();
    }
}

TEST(ImposeErrors, CorruptLineNamesLineAndColumn) {
    std::string head = "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m\n";
    std::string text = head;
    for (int i = 0; i < 100; ++i)
        text +=
            std::to_string(0.1 * i) + ",3.2e-4," + (i == 60 ? "3.1e-4x" : "3.2e-4") + ",38,37\n";
    // Line 62: the header is line 1, row i on line i + 2.
    try {
        (void)sim::read_real_recording(write_file("late.csv", text), {}, {});
        FAIL() << "no error";
    } catch (const common::RecordingError& e) {
        EXPECT_EQ(e.where().line, 62);
        EXPECT_EQ(e.where().column, 3);
        EXPECT_EQ(e.key(), "q_out_m3s");
    }
    // Among the first rows too (those the period is measured from).
    text = head + "0.0,3.2e-4,3.2e-4,38,37\n0.1,3.2e-4,3.2e-4,38,37\n0.2,3.2e-4,3.2e-4,abc,37\n";
    try {
        (void)sim::read_real_recording(write_file("early.csv", text), {}, {});
        FAIL() << "no error";
    } catch (const common::RecordingError& e) {
        EXPECT_EQ(e.where().line, 4);
        EXPECT_EQ(e.where().column, 4);
        EXPECT_EQ(e.key(), "h_in_m");
    }
}

TEST(ImposeErrors, ScenarioLeakOutsideTheCroppedRecording) {
    const std::string path = write_file("scenario.yaml",
                                        "duration_s: 600\n"
                                        "pump:\n"
                                        "  - {t_s: 0, speed: 0.86}\n"
                                        "leaks:\n"
                                        "  - {position_m: 42.0, flow_m3s: 1.0e-4,\n"
                                        "     t_s: 450}\n");
    const plant::Scenario scenario = common::load_scenario(path, config());
    sim::ImposeOptions o = options(run2);
    o.to_s = 400.0;
    try {
        const sim::Imposer imposer(config(), scenario, path, o);
        FAIL() << "no error";
    } catch (const common::ConfigError& e) {
        EXPECT_EQ(e.key(), "leaks[0].t_s");
        EXPECT_EQ(e.where().file, path);
        EXPECT_EQ(e.where().line, 6);
        const std::string what = e.what();
        EXPECT_NE(what.find("450"), std::string::npos) << what;
        EXPECT_NE(what.find("cut to the recording's"), std::string::npos) << what;
        EXPECT_NE(what.find("cropped to 0–400 s"), std::string::npos) << what;
    }
    // Inside: fine, and the summary says the duration was cut.
    o.to_s = 500.0;
    const sim::Imposer imposer(config(), scenario, path, o);
    const sim::ImposedData d = imposer.impose(imposer.scenario(), 0.0);
    EXPECT_TRUE(d.source.duration_cut());
    EXPECT_NEAR(d.source.duration_s, 500.0, 0.2);
    EXPECT_DOUBLE_EQ(d.source.scenario_duration_s, 600.0);
    EXPECT_NEAR(d.source.to_s, 500.0, 0.11);
}

TEST(ImposeErrors, BadCropAndScales) {
    const plant::Scenario scenario = leak_scenario(100.0, 50.0);
    auto key_of = [&](const sim::ImposeOptions& o) -> std::string {
        try {
            const sim::Imposer imposer(config(), scenario, "", o);
        } catch (const common::ConfigError& e) {
            return e.key();
        }
        return "no error";
    };
    sim::ImposeOptions o = options(run2);
    o.from_s = 300.0;
    o.to_s = 200.0;
    EXPECT_EQ(key_of(o), "--from");
    o.to_s = 300.05;  // one row
    EXPECT_EQ(key_of(o), "--from");
    o = options(run2);
    o.from_s = 10000.0;  // beyond the end
    EXPECT_EQ(key_of(o), "--from");
    o = options(run2);
    o.flow_scale = 0.0;
    EXPECT_EQ(key_of(o), "--flow-scale");
    o = options(run2);
    o.head_scale = -1.0;
    EXPECT_EQ(key_of(o), "--head-scale");
    o = options(run2);
    o.recording_head_span_m = 0.0;
    EXPECT_EQ(key_of(o), "--recording-head-span-m");
    o = options(run2);
    o.shift_s = NAN;
    EXPECT_EQ(key_of(o), "--shift");
    // A recording of a pipe that does not flow cannot set the flows' scale.
    EXPECT_EQ(key_of(options(constant_recording(120.0, 0.0, 0.0, 38.0, 37.0))), "q_in_m3s");
}

TEST(ImposeErrors, SensorFaultsAreRefused) {
    const std::string text =
        "duration_s: 100\npump:\n  - {t_s: 0, speed: 0.86}\nfaults:\n"
        "  - {t_s: 10, channel: q_in, kind: open_loop}\n";
    const plant::Scenario scenario = common::parse_scenario(text, "faulty", config());
    try {
        const sim::Imposer imposer(config(), scenario, "", options(run2));
        FAIL() << "no error";
    } catch (const common::ConfigError& e) {
        EXPECT_EQ(e.key(), "faults[0]");
    }
}

TEST(ImposeReal, TwoPercentLeakOnRun2) {
    const plant::Scenario scenario = common::load_scenario(leak_at_450s, config());
    const sim::Imposer imposer(config(), scenario, leak_at_450s, options(run2));
    const sim::ImposedData d = imposer.impose(imposer.scenario(), 0.0);
    const double dt = config().engine.sample_period_s;
    const auto rows = static_cast<std::size_t>(std::floor(610.0 / dt + 1e-9));
    ASSERT_EQ(d.rows(), rows);
    EXPECT_FALSE(d.source.duration_cut());  // 610 s of 614 s
    EXPECT_EQ(d.source.rows, 6140u);

    const std::string out = temp_path("imposed.csv");
    sim::write_replay_csv(d, out);
    EXPECT_EQ(count_lines(out), rows + 1);  // and the header

    const sim::RunSummary s = sim::run_imposed(config(), d, {});
    EXPECT_EQ(s.samples, static_cast<long>(rows));
    ASSERT_TRUE(s.scored);
    ASSERT_TRUE(s.truth);
    EXPECT_DOUBLE_EQ(s.truth->leak_start_s, 450.0);
    EXPECT_DOUBLE_EQ(s.truth->position_m, 42.5);
    EXPECT_NEAR(s.truth->leak_flow_m3s, 1.0e-4, 5e-6);  // 2 %, under the heads at the end
    ASSERT_TRUE(s.imposed);
    EXPECT_EQ(s.imposed->recording, run2);
    // The detection as scored for a simulated run (the detector is being reworked: whether it
    // finds this leak on real noise is reported, not asserted).
    const nlohmann::json j = sim::to_json(s);
    for (const char* key : {"detection_delay_s", "position_error_m", "leak_flow_error_pct",
                            "false_alarms", "truth", "imposed"})
        EXPECT_TRUE(j.contains(key)) << key;
    if (s.detection_delay_s) {
        EXPECT_GE(*s.detection_delay_s, 0.0);
        RecordProperty("detection_delay_s", std::to_string(*s.detection_delay_s));
    }
    if (s.position_error_m) RecordProperty("position_error_m", std::to_string(*s.position_error_m));
    EXPECT_EQ(s.detection_delay_s.has_value(),
              std::any_of(s.alarm_times_s.begin(), s.alarm_times_s.end(),
                          [](double t) { return t >= 450.0; }));

    // The CSV replayed by `leaksim replay` is the run above, alarm for alarm.
    sim::RunSummary replayed = sim::run_replay(config(), out, {});
    EXPECT_EQ(replayed.samples, s.samples);
    EXPECT_EQ(replayed.alarm_times_s, s.alarm_times_s);
    EXPECT_EQ(replayed.position_m, s.position_m);
    EXPECT_EQ(replayed.phi_min, s.phi_min);
    EXPECT_EQ(replayed.faults, s.faults);
    EXPECT_EQ(replayed.final_state, s.final_state);
}

TEST(ImposeReal, TextSummarySaysWhatWasImposed) {
    const plant::Scenario scenario = common::load_scenario(leak_at_450s, config());
    sim::ImposeOptions o = options(run2);
    o.to_s = 500.0;
    plant::Scenario early = scenario;
    early.leaks.front().t_s = 300.0;
    const sim::Imposer imposer(config(), early, "", o);
    const sim::RunSummary s =
        sim::run_imposed(config(), imposer.impose(imposer.scenario(), 0.0), {});
    const std::string text = sim::to_text(s);
    EXPECT_NE(text.find("cut to the recording's cropped length"), std::string::npos) << text;
    EXPECT_NE(text.find("truth"), std::string::npos) << text;
    EXPECT_NE(text.find("detection delay"), std::string::npos) << text;
    EXPECT_NE(text.find("position error"), std::string::npos) << text;
    const nlohmann::json j = sim::to_json(s);
    EXPECT_TRUE(j["imposed"]["duration_cut"].get<bool>());
    EXPECT_NEAR(j["imposed"]["duration_s"].get<double>(), 500.0, 0.2);
}

}  // namespace
