// Issue 4 §3 in reduced form (fewer seeds than the README's table): the targets of the improved
// detector, on the nominal plant and on plants it was not tuned to. Release build only (`long`).

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "hil_support.hpp"

using namespace leakd;

namespace {

class Targets : public testing::TestWithParam<const char*> {};

TEST_P(Targets, TwoAndOnePercentLeaksAlongThePipe) {
    const common::Config config = test::sim_config();
    const auto results =
        test::sweep(config, GetParam(), 2, {10.0, 20.0, 42.0, 64.5, 75.0}, "1%,2%");
    for (const auto& g : test::groups(results)) {
        SCOPED_TRACE(g.leak + " at " + std::to_string(g.position_m) + " m");
        EXPECT_EQ(g.false_alarms(), 0);
        EXPECT_EQ(g.detected(), static_cast<int>(g.runs.size()));
        EXPECT_LE(g.max_abs_magnitude_error_pct(), 2.0);
        // Two seeds: their mean spreads more than the README's five (0.37 m and 0.74 m worst on
        // the nominal plant, scripts/accuracy-report); the friction level's memory is chosen by
        // likelihood on a few minutes of data and moves the mean of two by up to 0.1 m.
        if (g.leak == "2%") {
            EXPECT_LE(g.mean_abs_error(), 0.5);
            EXPECT_LE(g.error_std(), 1.0);
            EXPECT_LE(g.max_delay(), 24.0);
        } else {
            EXPECT_LE(g.mean_abs_error(), 1.0);
            EXPECT_LE(g.max_delay(), 60.0);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Plants, Targets,
                         testing::Values("config/scenarios/experiment1.yaml",
                                         "config/scenarios/robustness/op-change-during-leak.yaml",
                                         "config/scenarios/robustness/meter-offset.yaml",
                                         "config/scenarios/robustness/noise-x0.5.yaml",
                                         "config/scenarios/robustness/roughness-0.01mm.yaml",
                                         "config/scenarios/robustness/roughness-0.1mm.yaml",
                                         "config/scenarios/robustness/pump-and-outlet.yaml",
                                         // three times the noise needs more data than
                                         // experiment 1's (docs/accuracy.md §3)
                                         "config/scenarios/robustness/noise-x3-long.yaml"));

/// The worst mean |error| per leak size over 3 seeds of 1 % and 2 % leaks at 10, 42 and 75 m
/// on `scenario` with `overrides`; with `check`, every leak found, none before it, and every
/// interval covering its truth.
std::map<std::string, double> worst_errors(const char* scenario,
                                           const std::vector<std::string>& overrides, bool check) {
    std::map<std::string, double> w;
    const auto results =
        test::sweep(test::sim_config(overrides), scenario, 3, {10.0, 42.0, 75.0}, "1%,2%");
    for (const auto& g : test::groups(results)) {
        SCOPED_TRACE(g.leak + " at " + std::to_string(g.position_m) + " m");
        if (check) {
            EXPECT_EQ(g.false_alarms(), 0);
            EXPECT_EQ(g.detected(), static_cast<int>(g.runs.size()));
            EXPECT_EQ(g.covered(), g.isolated());
        }
        w[g.leak] = std::max(w[g.leak], g.mean_abs_error());
    }
    return w;
}

// A plant whose friction does not follow the flow (a constant f: the paper's model, and
// TSNet's), learnt through the Swamee–Jain shape: the exponent learnt across experiment 1's
// operating-point change (docs/algorithm.md, "The law's exponent") puts its leaks where the
// nominal plant's are; with the shape's exponent kept they were 2.3 m and 4.1 m off at worst
// (5 seeds), and even the 2 % leaks beyond the targets.
TEST(ConstantFriction, TheLawsExponentIsLearntAcrossTheOperatingPointChange) {
    const char* scenario = "config/scenarios/study/friction-constant.yaml";
    auto worst = [&](const std::vector<std::string>& overrides, bool check) {
        return worst_errors(scenario, overrides, check);
    };
    const auto learnt = worst({}, true);
    EXPECT_LE(learnt.at("2%"), 0.5);
    EXPECT_LE(learnt.at("1%"), 1.0);
    const auto kept = worst({"detector.learning.exponent_resolved_sigmas=0"}, false);
    EXPECT_GT(kept.at("2%"), 1.0);
}

// TSNet's set-up at one operating point (a reservoir, a fixed outlet demand, f constant;
// docs/algorithm.md, "The exponent's uncertainty"): nothing tells the law's exponent, and the
// shape's (Swamee–Jain's, about 0.115 above the plant's 0) places the leaks at 75 m about 4.5 m
// short. The interval counts the exponent's uncertainty and covers every one; without it
// (exponent_std 0) it missed them, 16 of 30 covered for five seeds.
TEST(ConstantFriction, AtOneOperatingPointTheIntervalCountsTheExponentsUncertainty) {
    const char* scenario = "config/scenarios/study/reservoir-demand-friction-constant.yaml";
    const auto counted = worst_errors(scenario, {}, true);
    EXPECT_GT(counted.at("2%"), 3.0) << "the shape's exponent no longer misplaces these leaks";
    // One flow all run: the prior's uncertainty, as the summary reports it.
    const auto one = test::run(test::sim_config(), scenario, 1);
    ASSERT_TRUE(one.friction_exponent_std.has_value());
    EXPECT_EQ(*one.friction_exponent_std, 0.12);
    int covered = 0, isolated = 0;
    const auto uncounted = test::sweep(test::sim_config({"detector.friction_law.exponent_std=0"}),
                                       scenario, 3, {75.0}, "1%,2%");
    for (const auto& g : test::groups(uncounted)) {
        covered += g.covered();
        isolated += g.isolated();
    }
    EXPECT_GT(isolated, 0);
    EXPECT_LT(covered, isolated);
}

// An independent simulator's recording without noise (docs/algorithm.md, "Spikes"): the
// reservoir's head constant from the first sample, the flows constant but for the leak's ramp.
// No channel is stuck (all four were, and the run never left FAULT), and the leak is found and
// placed as on a noisy plant, within its interval.
TEST(NoiseFree, ASimulationWithoutNoiseIsNoStuckSensorAndItsLeaksArePlaced) {
    // TSNet's set-up at one flow, and experiment 1 with its pump step: in the second the DAQ's
    // rounding is all the measurement's error, and the interval counts it in full (the bias's
    // every harmonic: docs/algorithm.md, "The heads' resolution"); with the first harmonic
    // alone the 1 % leak at 10 m was 0.71 m off, outside its 0.62 m.
    for (const char* scenario : {"config/scenarios/study/reservoir-demand-noise-off.yaml",
                                 "config/scenarios/study/noise-off.yaml"}) {
        SCOPED_TRACE(scenario);
        const auto results =
            test::sweep(test::sim_config(), scenario, 1, {10.0, 42.0, 75.0}, "1%,2%");
        for (const auto& g : test::groups(results)) {
            SCOPED_TRACE(g.leak + " at " + std::to_string(g.position_m) + " m");
            ASSERT_EQ(g.runs.size(), 1u);
            const sim::RunSummary& r = *g.runs.front();
            EXPECT_TRUE(r.faults.empty()) << r.faults.front();
            EXPECT_EQ(r.final_state, core::EngineState::isolated);
            EXPECT_EQ(g.false_alarms(), 0);
            EXPECT_EQ(g.covered(), 1);
        }
    }
}

// A leak that opens over ten minutes (docs/algorithm.md, "A step in the balance"): the
// learner, 60 s behind the data, sees it grow for minutes before the alarm. Without the
// balance guard it learnt the leak as the meters' offset and most 1 % leaks were never found
// (docs/accuracy.md §3); with it every one is, and placed within the targets' distances
// (0.46 m and 0.86 m worst for five seeds), the delays counted from the leak's first trickle.
TEST(SlowLeak, ALeakOpeningOverTenMinutesIsFoundAndPlaced) {
    const char* scenario = "config/scenarios/robustness/slow-leak.yaml";
    const auto results = test::sweep(test::sim_config(), scenario, 3, {10.0, 42.0, 75.0}, "1%,2%");
    for (const auto& g : test::groups(results)) {
        SCOPED_TRACE(g.leak + " at " + std::to_string(g.position_m) + " m");
        EXPECT_EQ(g.false_alarms(), 0);
        EXPECT_EQ(g.detected(), static_cast<int>(g.runs.size()));
        EXPECT_LE(g.mean_abs_error(), g.leak == "2%" ? 1.0 : 2.0);
        EXPECT_EQ(g.covered(), g.isolated());
    }
    int found_unguarded = 0, cases = 0;
    const auto unguarded =
        test::sweep(test::sim_config({"detector.learning.balance_guard_sigmas=0"}), scenario, 3,
                    {10.0, 42.0, 75.0}, "1%");
    for (const auto& g : test::groups(unguarded)) {
        found_unguarded += g.detected();
        cases += static_cast<int>(g.runs.size());
    }
    EXPECT_LT(found_unguarded, cases) << "the guard made no difference";
}

// A pipe that has run leak-free for an hour while the water warms by 2 degC/h, with every
// instrument of the combined variant (docs/algorithm.md, "The level's slope after the alarm",
// A6): the hour resolves the friction level's slope, and the fit after the alarm keeps close to
// it. With the slope's square as the prior's doubt, as for minutes of data
// (`level_slope_resolved_sigmas: 0`), the fit followed the noisy data after the leak instead:
// 1.64 m and 3.11 m worst mean on these three seeds, 25 of 30 cases covered on five.
TEST(WarmingPipe, AnHoursLearntSlopeHoldsThePositionAndItsInterval) {
    const char* scenario = "config/scenarios/instruments/combined-1h.yaml";
    const std::vector<double> positions{10.0, 42.0, 75.0};
    double worst_two = 0.0;
    const auto results = test::sweep(test::sim_config(), scenario, 3, positions, "1%,2%");
    for (const auto& g : test::groups(results)) {
        SCOPED_TRACE(g.leak + " at " + std::to_string(g.position_m) + " m");
        EXPECT_EQ(g.false_alarms(), 0);
        EXPECT_EQ(g.detected(), static_cast<int>(g.runs.size()));
        EXPECT_LE(g.mean_abs_error(), g.leak == "2%" ? 1.0 : 2.0);
        EXPECT_EQ(g.covered(), g.isolated());
        if (g.leak == "2%") worst_two = std::max(worst_two, g.mean_abs_error());
    }
    double worst_unresolved = 0.0;
    const auto unresolved =
        test::sweep(test::sim_config({"detector.learning.level_slope_resolved_sigmas=0"}), scenario,
                    3, positions, "2%");
    for (const auto& g : test::groups(unresolved))
        worst_unresolved = std::max(worst_unresolved, g.mean_abs_error());
    EXPECT_GT(worst_unresolved, worst_two + 0.3) << "the resolved slope made no difference";
}

// The same hour of warming, then the water steady from the leak's onset: the slope learnt before
// the leak is wrong after it. The interval reaches the fit that doubts the slope as a whole (A6;
// without that reach it covered 5 of 30 cases on five seeds), and the prior's doubt of a resolved
// slope, 5 of its standard errors, lets the data after the leak move the fit off it enough for
// the targets; with 3 the 1 % leaks were 2.13 m off at worst on these three seeds.
TEST(WarmingPipe, AWarmingThatStopsAtTheLeakIsWithinTheInterval) {
    const char* scenario = "config/scenarios/instruments/warming-1h-stops.yaml";
    double worst_one = 0.0;
    const auto results = test::sweep(test::sim_config(), scenario, 3, {10.0, 42.0, 75.0}, "1%,2%");
    for (const auto& g : test::groups(results)) {
        SCOPED_TRACE(g.leak + " at " + std::to_string(g.position_m) + " m");
        EXPECT_EQ(g.detected(), static_cast<int>(g.runs.size()));
        EXPECT_EQ(g.covered(), g.isolated());
        EXPECT_LE(g.mean_abs_error(), g.leak == "2%" ? 1.0 : 2.0);
        if (g.leak == "1%") worst_one = std::max(worst_one, g.mean_abs_error());
    }
    double worst_three = 0.0;
    const auto doubted_less =
        test::sweep(test::sim_config({"detector.learning.level_slope_resolved_sigmas=3"}), scenario,
                    3, {10.0, 42.0, 75.0}, "1%");
    for (const auto& g : test::groups(doubted_less))
        worst_three = std::max(worst_three, g.mean_abs_error());
    EXPECT_GT(worst_three, worst_one + 0.1) << "the wider doubt made no difference";
}

// What the operator sees of it: the estimates say the learning is held (status
// `detector.learning_held`, the journal's line) from within the leak's opening until the alarm,
// never after it, and never without the guard.
TEST(SlowLeak, TheHeldLearningIsReportedUntilTheAlarm) {
    const char* scenario = "config/scenarios/robustness/slow-leak.yaml";  // opens from 600 s
    double first_held = -1.0;
    bool held_outside_monitoring = false;
    const sim::RunSummary s =
        test::run(test::sim_config(), scenario, 1, [&](const core::Estimate& e) {
            if (e.learning_held && first_held < 0.0) first_held = e.t_s;
            if (e.learning_held && e.state != core::EngineState::monitoring)
                held_outside_monitoring = true;
        });
    ASSERT_FALSE(s.alarm_times_s.empty());
    EXPECT_GT(first_held, 600.0);
    EXPECT_LT(first_held, s.alarm_times_s.front());
    EXPECT_FALSE(held_outside_monitoring);
    bool ever = false;
    (void)test::run(test::sim_config({"detector.learning.balance_guard_sigmas=0"}), scenario, 1,
                    [&](const core::Estimate& e) { ever = ever || e.learning_held; });
    EXPECT_FALSE(ever);
}

TEST(LeakFreeDay, NoAlarmInADayOfOperatingPointChanges) {
    const common::Config config = test::sim_config();
    const sim::RunSummary s = test::run(config, "config/scenarios/leak-free-day.yaml", 1);
    EXPECT_TRUE(s.alarm_times_s.empty())
        << "first false alarm at " << s.alarm_times_s.front() << " s";
    EXPECT_EQ(s.final_state, core::EngineState::monitoring);
    EXPECT_GT(s.samples, 700000);
}

TEST(LeakFreeDay, NoAlarmWithThreeTimesTheNoise) {
    // The same detector configuration on a noisier plant: the adaptive threshold follows.
    const common::Config config = test::sim_config();
    plant::Scenario day = test::scenario(config, "config/scenarios/leak-free-day.yaml");
    const plant::Scenario noisy =
        test::scenario(config, "config/scenarios/robustness/noise-x3.yaml");
    day.plant = noisy.plant;
    sim::RunOptions o;
    const sim::RunSummary s = sim::run_scenario(config, day, o);
    EXPECT_TRUE(s.alarm_times_s.empty())
        << "first false alarm at " << s.alarm_times_s.front() << " s";
}

// Issue 12 as scripts/accuracy-report --part instruments runs it (5 seeds; the leak-free 6 h
// runs reduced to one seed): one detector configuration on real instruments. The variants where the
// targets hold: 2 % leaks within 1.0 m and 30 s, 1 % within 2.0 m and 60 s, every leak found, no
// false alarm.
struct Instruments {
    const char* scenario;
    bool temperatures;     ///< the inlet and outlet temperatures measured (daq.inputs.t_in, t_out)
    bool coverage;         ///< the 95 % interval covers the truth (90 % of the report's cases)
    bool accuracy = true;  ///< the position and delay targets hold (not yet on all variants)
};

void PrintTo(const Instruments& i, std::ostream* os) {
    *os << i.scenario << (i.temperatures ? " with temperatures" : "");
}

const std::vector<std::string> temperature_inputs = {
    "daq.inputs.t_in={channel: 4, at_4ma: 0.0, at_20ma: 50.0}",
    "daq.inputs.t_out={channel: 5, at_4ma: 0.0, at_20ma: 50.0}"};

// level_trend: auto (docs/algorithm.md, "With the temperatures read"): with the temperatures read
// the law follows the viscosity, the level is held and the interval widened by its slope; the
// combined variant's positions then meet the targets, where the slope fitted after the alarm
// follows the heads' noise (3 seeds: 0.66 m / 1.35 m worst mean error against 0.99 m / 1.86 m).
// Without temperatures auto is the fit, to the bit.
TEST(WarmingPipe, WithTemperaturesReadTheLevelIsHeldAndWithoutThemFitted) {
    const char* scenario = "config/scenarios/instruments/combined.yaml";
    auto worst = [&](const std::vector<std::string>& overrides, bool check) {
        return worst_errors(scenario, overrides, check);
    };
    auto fitted = temperature_inputs;
    fitted.emplace_back("detector.learning.level_trend=fit");
    const auto held = worst(temperature_inputs, true);
    const auto fit = worst(fitted, false);
    EXPECT_LE(held.at("2%"), 1.0);
    EXPECT_LE(held.at("1%"), 2.0);
    EXPECT_GT(fit.at("2%") - held.at("2%"), 0.15);

    const sim::RunSummary a = test::run(test::sim_config(), scenario, 1);
    const sim::RunSummary f =
        test::run(test::sim_config({"detector.learning.level_trend=fit"}), scenario, 1);
    ASSERT_TRUE(a.position_m.has_value() && f.position_m.has_value());
    EXPECT_EQ(*a.position_m, *f.position_m);
    EXPECT_EQ(a.position_ci95_m, f.position_ci95_m);
}

class RealInstruments : public testing::TestWithParam<Instruments> {};

TEST_P(RealInstruments, TwoAndOnePercentLeaksAtThreePositions) {
    const auto& p = GetParam();
    const common::Config config =
        test::sim_config(p.temperatures ? temperature_inputs : std::vector<std::string>{});
    const auto results = test::sweep(config, p.scenario, 5, {10.0, 42.0, 75.0}, "1%,2%");
    int covered = 0, isolated = 0;
    for (const auto& g : test::groups(results)) {
        SCOPED_TRACE(g.leak + " at " + std::to_string(g.position_m) + " m");
        EXPECT_EQ(g.false_alarms(), 0);
        EXPECT_EQ(g.detected(), static_cast<int>(g.runs.size()));
        if (p.accuracy && g.leak == "2%") {
            EXPECT_LE(g.mean_abs_error(), 1.0);
            EXPECT_LE(g.max_delay(), 30.0);
        } else if (p.accuracy) {
            EXPECT_LE(g.mean_abs_error(), 2.0);
            EXPECT_LE(g.max_delay(), 60.0);
        }
        covered += g.covered();
        isolated += g.isolated();
    }
    // The report's target: 90 % of the 30 cases.
    if (p.coverage) {
        EXPECT_GE(10 * covered, 9 * isolated) << covered << "/" << isolated;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Plants, RealInstruments,
    testing::Values(Instruments{"config/scenarios/instruments/head-noise-0.02.yaml", false, true},
                    Instruments{"config/scenarios/instruments/quantised.yaml", false, true},
                    Instruments{"config/scenarios/instruments/held.yaml", false, true},
                    Instruments{"config/scenarios/instruments/damped-meters.yaml", false, true},
                    Instruments{"config/scenarios/instruments/warming.yaml", true, true},
                    // Without the temperatures the level's slope after the alarm is fitted
                    // (docs/algorithm.md, "The level's slope after the alarm"): 0.64 m and
                    // 1.25 m worst.
                    Instruments{"config/scenarios/instruments/warming.yaml", false, true},
                    // Not within the position targets (1.23 m for 2 % leaks: docs/accuracy.md
                    // §5), but its interval must say so.
                    Instruments{"config/scenarios/instruments/combined.yaml", false, true, false},
                    // All of them with the temperatures measured: the targets hold (0.88 m and
                    // 1.77 m worst).
                    Instruments{"config/scenarios/instruments/combined.yaml", true, true},
                    // An outlet meter calibrated 3 % high: the meters' difference moves with the
                    // flow, and its slope is learnt (docs/algorithm.md, "The meters' offset and
                    // the flow").
                    Instruments{"config/scenarios/instruments/meter-span-error.yaml", false, true},
                    // Meters like the real bench's (their difference moves by 12.6 % of a change
                    // of the flow): every leak found, no false alarm at the operating-point
                    // change, the interval wide; within the targets since the friction law's
                    // exponent is learnt, the level seeing the meters' mean as an exponent (0.84 m
                    // and 1.14 m worst, 1.57 m and 3.21 m before: docs/algorithm.md, "The law's
                    // exponent").
                    Instruments{"config/scenarios/instruments/bench-like-meters.yaml", false, true},
                    // The same difference shared by the two meters: the leak's change of each
                    // flow is misread by half of δ's slope, which the isolation takes off
                    // (docs/algorithm.md, "The meters' offset and the flow"); with δ frozen at
                    // the flow before the leak, 2.96 m and 3.20 m worst and 25 of 30
                    // covered.
                    Instruments{"config/scenarios/instruments/meter-spans-both.yaml", false,
                                true}));

class LeakFreeInstruments : public testing::TestWithParam<Instruments> {};

// Six hours of operating-point changes: no alarm, and the learnt threshold engages within the
// first 10 minutes (until then the default, Φ of a 10 % leak, is in force).
TEST_P(LeakFreeInstruments, NoAlarmAndTheThresholdLearntWithinTenMinutes) {
    const auto& p = GetParam();
    const common::Config config =
        test::sim_config(p.temperatures ? temperature_inputs : std::vector<std::string>{});
    double engaged = -1.0;
    const sim::RunSummary s = test::run(config, p.scenario, 1, [&](const core::Estimate& e) {
        // The default is −11·(0.1·Q/2)², about −6e-7 here; a learnt one is far less negative.
        if (engaged < 0 && e.state == core::EngineState::monitoring && e.threshold > -1e-7)
            engaged = e.t_s;
    });
    EXPECT_TRUE(s.alarm_times_s.empty())
        << "first false alarm at " << s.alarm_times_s.front() << " s";
    EXPECT_GT(engaged, 0.0) << "the learnt threshold never engaged";
    EXPECT_LE(engaged, 600.0);
}

INSTANTIATE_TEST_SUITE_P(
    Plants, LeakFreeInstruments,
    testing::Values(
        Instruments{"config/scenarios/instruments/head-noise-0.02-leak-free-6h.yaml", false, false},
        Instruments{"config/scenarios/instruments/quantised-leak-free-6h.yaml", false, false},
        Instruments{"config/scenarios/instruments/held-leak-free-6h.yaml", false, false},
        Instruments{"config/scenarios/instruments/damped-meters-leak-free-6h.yaml", false, false},
        Instruments{"config/scenarios/instruments/warming-leak-free-6h.yaml", false, false},
        Instruments{"config/scenarios/instruments/combined-leak-free-6h.yaml", false, false},
        Instruments{"config/scenarios/instruments/combined-leak-free-6h.yaml", true, false},
        Instruments{"config/scenarios/instruments/head-noise-x10-leak-free-6h.yaml", false, false},
        Instruments{"config/scenarios/instruments/flow-noise-x5-leak-free-6h.yaml", false, false},
        Instruments{"config/scenarios/instruments/meter-span-error-leak-free-6h.yaml", false,
                    false},
        Instruments{"config/scenarios/instruments/bench-like-meters-leak-free-6h.yaml", false,
                    false},
        Instruments{"config/scenarios/instruments/meter-spans-both-leak-free-6h.yaml", false,
                    false}));

// Leaks imposed on the real bench's leak-free recordings (as scripts/accuracy-report's real
// rows, with its five seeds): on each run every 2 % and 1 % leak is found, with no false alarm,
// and the interval covers the truth in five of six isolated cases or more (the report: 28, 30
// and 30 of 30). On run 4 three of the fifteen 1 % leaks were found while Φ was learnt from the
// tail of its meters' 5 % offset (docs/algorithm.md, "The alarm threshold"); on run 1 three were
// never found, and six only after 7–9 minutes, before the meters' difference was learnt as a
// function of the flow (experiment 1's pump step moves it: "The meters' offset and the flow").
// On run 2 one seed's 1 % leaks were never found before the balance guard: learnt 60 s after
// their onset, they widened the threshold faster than their Φ grew ("A step in the balance").
struct RealRecording {
    const char* recording;
    std::optional<double> to_s;
};

void PrintTo(const RealRecording& r, std::ostream* os) {
    *os << r.recording;
}

class ImposedOnRealData : public testing::TestWithParam<RealRecording> {};

TEST_P(ImposedOnRealData, EveryLeakIsFoundAndTheIntervalCoversIt) {
    const auto& p = GetParam();
    sim::ImposeOptions impose;
    impose.recording = test::source_path(std::string("tests/data/whut-bench/") + p.recording);
    impose.to_s = p.to_s;
    impose.loop = true;
    const auto results = test::sweep(test::sim_config(), "config/scenarios/experiment1.yaml", 5,
                                     {10.0, 42.0, 75.0}, "1%,2%", impose);
    int covered = 0, isolated = 0;
    for (const auto& g : test::groups(results)) {
        SCOPED_TRACE(g.leak + " at " + std::to_string(g.position_m) + " m");
        EXPECT_EQ(g.false_alarms(), 0);
        EXPECT_EQ(g.detected(), static_cast<int>(g.runs.size()));
        // 2 % leaks within the target's 30 s; 1 % leaks within 95 s, not the target's 60 s: run
        // 2's slowest seed, whose balance had wandered low at the onset, crosses the balance
        // guard a minute late (87 s held from where the balance left its level, 107 s with only
        // the last 30 s before the crossing held: docs/algorithm.md, "A step in the balance").
        EXPECT_LE(g.max_delay(), g.leak == "2%" ? 30.0 : 95.0);
        covered += g.covered();
        isolated += g.isolated();
    }
    EXPECT_GE(6 * covered, 5 * isolated) << covered << "/" << isolated;
}

INSTANTIATE_TEST_SUITE_P(Bench, ImposedOnRealData,
                         testing::Values(RealRecording{"run1-1pump.csv", std::nullopt},
                                         RealRecording{"run2-2pumps.csv", std::nullopt},
                                         RealRecording{"run4-4pumps.csv", 770.0}));

/// Run 4 as the accuracy report imposes on it: cut at 770 s, looped.
sim::ImposeOptions run4() {
    sim::ImposeOptions o;
    o.recording = test::source_path("tests/data/whut-bench/run4-4pumps.csv");
    o.to_s = 770.0;
    o.loop = true;
    return o;
}

/// The first alarm on run4() shifted by shift_s with experiment 1's leak; −1 without one.
double first_alarm_on_run4(const common::Config& config, double shift_s) {
    const plant::Scenario scenario = test::scenario(config, "config/scenarios/experiment1.yaml");
    const sim::Imposer imposer(config, scenario, "", run4());
    const sim::RunSummary s =
        sim::run_imposed(config, imposer.impose(imposer.scenario(), shift_s), {});
    return s.alarm_times_s.empty() ? -1.0 : s.alarm_times_s.front();
}

// Run 4 at 397.8 s: the outlet meter spikes to 15 L/s (flagged, bridged) while both heads surge,
// and the observer's answer to the surge takes Φ past the learnt threshold for about 5 s. The
// balance is below its leak-free mean meanwhile, so it is no leak (docs/algorithm.md, "The
// balance confirms the alarm"); without that check it was a false alarm at 513.3 s, 87 s before
// the leak, which then went unreported (20 seeds of the real rows: 15 such cases, all this one).
TEST(Bench, AnOutletMeterSpikeWithTheHeadsSurgingIsNoLeak) {
    const double confirmed = first_alarm_on_run4(test::sim_config(), 654.5);
    EXPECT_GE(confirmed, 600.0) << "a false alarm";
    EXPECT_LE(confirmed, 640.0) << "the 2 % leak at 600 s not found within 40 s";
    EXPECT_NEAR(first_alarm_on_run4(
                    test::sim_config({"detector.learning.balance_confirms_alarm=false"}), 654.5),
                513.3, 1.0);
}

// Run 4's twenty shifts (the sweep's seeds 1-20), a 1 % leak at 20 m. The outlet's spikes, in
// Φ's statistics, widened the learnt threshold: four of the twenty were found after more than
// 60 s or never. With the Φ the balance contradicts not learnt, two of them within 60 s
// (docs/algorithm.md, "The balance confirms the alarm").
TEST(Bench, Run4sSpikesHideFewerOnePercentLeaks) {
    // Cases found within 60 s, and cases with a false alarm.
    const auto count = [](const common::Config& config) {
        std::pair<int, int> n{0, 0};
        for (const auto& r :
             test::sweep(config, "config/scenarios/experiment1.yaml", 20, {20.0}, "1%", run4())) {
            if (r.summary.detection_delay_s && *r.summary.detection_delay_s <= 60.0) ++n.first;
            if (r.summary.false_alarms > 0) ++n.second;
        }
        return n;
    };
    const auto confirmed = count(test::sim_config());
    EXPECT_GE(confirmed.first, 18);
    EXPECT_EQ(confirmed.second, 0);
    const auto unconfirmed =
        count(test::sim_config({"detector.learning.balance_confirms_alarm=false"}));
    EXPECT_LE(unconfirmed.first, 16);
    EXPECT_EQ(unconfirmed.second, 1);  // shift 18's spike (AnOutletMeterSpikeWith...)
}

}  // namespace
