#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config_error_of.hpp"
#include "leakd/config/config.hpp"
#include "leakd/config/config_error.hpp"

using leakd::common::ConfigError;
using leakd::common::load_config;
using leakd::common::parse_config;
using testing::HasSubstr;

namespace {

using leakd::test::error_of;
using leakd::test::line_of;

std::string prototype_text() {
    std::ifstream in(std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The prototype with one line replaced (the first line matching `pattern`).
std::string with_line(const std::string& pattern, const std::string& replacement) {
    std::string text = prototype_text();
    const std::regex re(pattern);
    std::smatch m;
    if (!std::regex_search(text, m, re)) throw std::runtime_error("pattern not found: " + pattern);
    return text.substr(0, m.position(0)) + replacement + text.substr(m.position(0) + m.length(0));
}

TEST(ConfigLoader, ThePrototypeLoads) {
    const auto c = load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml");
    EXPECT_EQ(c.engine.reaches, 2);
    EXPECT_DOUBLE_EQ(c.engine.pipe.length_m, 85.0);
    EXPECT_DOUBLE_EQ(c.engine.filter_alpha, 0.95);
    EXPECT_DOUBLE_EQ(c.engine.correlation_lambda, 0.99);
    EXPECT_EQ(c.engine.correlation_shifts, 10);
    EXPECT_DOUBLE_EQ(c.engine.threshold, -6e-9);
    EXPECT_DOUBLE_EQ(c.engine.isolation_mu, 0.995);
    EXPECT_EQ(c.engine.magnitude_window, 200);
    EXPECT_DOUBLE_EQ(c.engine.friction.zeta, 0.05);
    EXPECT_EQ(c.engine.freeze_window, 170);
    EXPECT_EQ(c.engine.freeze_offset, 127);
    EXPECT_EQ(c.engine.isolation_method, leakd::core::IsolationMethod::steady_state);
    EXPECT_TRUE(c.engine.learning);
    EXPECT_TRUE(c.engine.adaptive_threshold);
    EXPECT_DOUBLE_EQ(c.engine.threshold_floor_leak_fraction, 0.0039);
    EXPECT_DOUBLE_EQ(c.engine.steadiness_sigmas, 5.0);
    EXPECT_EQ(c.engine.friction_law, leakd::core::FrictionLaw::Kind::swamee_jain);
    ASSERT_EQ(c.valves.size(), 3u);
    EXPECT_EQ(c.valves[0].name, "V-1");
    EXPECT_DOUBLE_EQ(c.valves[0].position_m, 20.0);
    EXPECT_DOUBLE_EQ(c.valves[1].real_m, 32.45);
    EXPECT_EQ(c.engine.position_map.size(), 5u);
    EXPECT_DOUBLE_EQ(c.engine.checks[2].max, 7.5);
}

TEST(ConfigLoader, UnknownKeyNamesKeyAndLine) {
    const std::string text = with_line("    mu: 0\\.995", "    mu: 0.995\n    muu: 0.9");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "detector.isolation.muu");
    EXPECT_EQ(e.where().line, line_of(text, "muu"));
    EXPECT_GT(e.where().column, 0);
    EXPECT_THAT(e.what(), HasSubstr("test.yaml:" + std::to_string(line_of(text, "muu"))));
    EXPECT_THAT(e.what(), HasSubstr("unknown key"));
}

TEST(ConfigLoader, WrongTypeNamesKeyLineAndValue) {
    const std::string text = with_line("shifts: 10 ", "shifts: ten ");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "detector.correlation.shifts");
    EXPECT_EQ(e.where().line, line_of(text, "shifts: ten"));
    EXPECT_THAT(e.what(), HasSubstr("expected an integer, got 'ten'"));
}

TEST(ConfigLoader, OutOfRangeNamesKeyAndRange) {
    const std::string text = with_line("lambda: 0\\.99", "lambda: 1.5");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "detector.correlation.lambda");
    EXPECT_EQ(e.where().line, line_of(text, "lambda: 1.5"));
    EXPECT_THAT(e.what(), HasSubstr("1.5 is out of range: it must be in (0, 1)"));
    const auto t = error_of(with_line("threshold: -6\\.0e-9", "threshold: 6.0e-9"));
    EXPECT_EQ(t.key(), "detector.correlation.threshold");
    EXPECT_THAT(t.what(), HasSubstr("less than 0"));
}

TEST(ConfigLoader, MissingValueNamesKeyAndItsSection) {
    const std::string text = with_line("  diameter_m: 0\\.0635 .*\n", "");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "pipe");
    EXPECT_THAT(e.what(), HasSubstr("'diameter_m' is missing (pipe.diameter_m)"));
    EXPECT_EQ(e.where().line, line_of(text, "length_m"));  // the section's first line
}

TEST(ConfigLoader, SyntaxErrorNamesLine) {
    const std::string text = with_line("  reaches: 2 ", "  reaches: [2 ");
    const auto e = error_of(text);
    EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));
    EXPECT_GT(e.where().line, 0);
}

TEST(ConfigLoader, PeriodMismatchIsLocatedAtTheSamplePeriod) {
    const std::string text = with_line("sample_period_s: 0\\.118", "sample_period_s: 0.059");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "detector.sample_period_s");
    EXPECT_EQ(e.where().line, line_of(text, "sample_period_s: 0.059"));
    EXPECT_THAT(e.what(), HasSubstr("reaches: 4 would fit"));
}

TEST(ConfigLoader, DuplicateKeyIsRefused) {
    const std::string text = with_line("  reaches: 2 ", "  reaches: 2\n  reaches: 3 ");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "detector.reaches");
    EXPECT_THAT(e.what(), HasSubstr("appears twice"));
}

TEST(ConfigLoader, BadEnumListsTheChoices) {
    const auto e = error_of(with_line("method: steady_state", "method: magic"));
    EXPECT_EQ(e.key(), "detector.isolation.method");
    EXPECT_THAT(e.what(),
                HasSubstr("'magic' is not one of: exact, linearised, sign_free, steady_state"));
}

TEST(ConfigLoader, LevelTrendIsAChoiceWithAutoByDefault) {
    EXPECT_EQ(parse_config(with_line("    level_trend: auto[^\n]*", ""), "test.yaml")
                  .engine.learning_level_trend,
              leakd::core::LevelTrend::automatic);
    EXPECT_EQ(parse_config(with_line("level_trend: auto", "level_trend: fit"), "test.yaml")
                  .engine.learning_level_trend,
              leakd::core::LevelTrend::fit);
    EXPECT_EQ(parse_config(with_line("level_trend: auto", "level_trend: extrapolate"), "test.yaml")
                  .engine.learning_level_trend,
              leakd::core::LevelTrend::extrapolate);
    EXPECT_EQ(parse_config(with_line("level_trend: auto", "level_trend: widen"), "test.yaml")
                  .engine.learning_level_trend,
              leakd::core::LevelTrend::widen);
    const auto e = error_of(with_line("level_trend: auto", "level_trend: sideways"));
    EXPECT_EQ(e.key(), "detector.learning.level_trend");
    EXPECT_THAT(e.what(),
                HasSubstr("'sideways' is not one of: off, widen, extrapolate, fit, auto"));
}

/// detector.learning.`key`: `value` in the prototype's YAML and by default (its line removed),
/// 0 accepted, a negative value refused naming the key and its line.
template <typename Get>
void expect_default_and_non_negative(const std::string& key, const std::string& value,
                                     double expected, Get get,
                                     const std::string& section = "detector.learning.") {
    EXPECT_DOUBLE_EQ(get(parse_config(prototype_text(), "test.yaml")), expected);
    EXPECT_DOUBLE_EQ(get(parse_config(with_line("    " + key + ": [^\n]*", ""), "test.yaml")),
                     expected);
    EXPECT_DOUBLE_EQ(get(parse_config(with_line(key + ": " + value, key + ": 0"), "test.yaml")),
                     0.0);
    const auto text = with_line(key + ": " + value, key + ": -2");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), section + key);
    EXPECT_EQ(e.where().line, line_of(text, key + ": -2"));
}

TEST(ConfigLoader, TheSlopesResolvedSigmasDefaultToFiveAndAreNotNegative) {
    expect_default_and_non_negative("level_slope_resolved_sigmas", "5", 5.0, [](const auto& c) {
        return c.engine.learning_slope_resolved_sigmas;
    });
}

TEST(ConfigLoader, TheExponentsResolvedSigmasDefaultToSevenAndAreNotNegative) {
    expect_default_and_non_negative("exponent_resolved_sigmas", "7", 7.0, [](const auto& c) {
        return c.engine.learning_exponent_resolved_sigmas;
    });
}

TEST(ConfigLoader, TheExponentsStdDefaultsToAPriorOfTwelveHundredthsAndIsNotNegative) {
    expect_default_and_non_negative(
        "exponent_std", "0.12", 0.12,
        [](const auto& c) { return c.engine.friction_law_exponent_std; }, "detector.friction_law.");
}

TEST(ConfigLoader, TheBalanceGuardsKeysAndTheirRanges) {
    const auto c = parse_config(
        with_line("balance_guard_hold_s: 600\\.0", "balance_guard_hold_s: 90"), "test.yaml");
    EXPECT_DOUBLE_EQ(c.engine.learning_guard_sigmas, 3.5);
    EXPECT_DOUBLE_EQ(c.engine.learning_guard_window_s, 10.0);
    EXPECT_DOUBLE_EQ(c.engine.learning_guard_hold_s, 90.0);
    // Without the keys, the same guard (EngineConfig's defaults).
    EXPECT_DOUBLE_EQ(parse_config(with_line("    balance_guard_sigmas: [^\n]*", ""), "test.yaml")
                         .engine.learning_guard_sigmas,
                     3.5);
    auto e = error_of(with_line("balance_guard_sigmas: 3\\.5", "balance_guard_sigmas: -1"));
    EXPECT_EQ(e.key(), "detector.learning.balance_guard_sigmas");
    EXPECT_EQ(e.where().line,
              line_of(with_line("balance_guard_sigmas: 3\\.5", "balance_guard_sigmas: -1"),
                      "balance_guard_sigmas: -1"));
    e = error_of(with_line("balance_guard_window_s: 10\\.0", "balance_guard_window_s: 0"));
    EXPECT_EQ(e.key(), "detector.learning.balance_guard_window_s");
}

TEST(ConfigLoader, TheBalanceConfirmsTheAlarmByDefault) {
    EXPECT_TRUE(parse_config(prototype_text(), "test.yaml").engine.learning_balance_confirms_alarm);
    EXPECT_TRUE(parse_config(with_line("    balance_confirms_alarm: [^\n]*", ""), "test.yaml")
                    .engine.learning_balance_confirms_alarm);
    EXPECT_FALSE(
        parse_config(with_line("balance_confirms_alarm: true", "balance_confirms_alarm: false"),
                     "test.yaml")
            .engine.learning_balance_confirms_alarm);
    const std::string bad =
        with_line("balance_confirms_alarm: true", "balance_confirms_alarm: sometimes");
    const auto e = error_of(bad);
    EXPECT_EQ(e.key(), "detector.learning.balance_confirms_alarm");
    EXPECT_EQ(e.where().line, line_of(bad, "balance_confirms_alarm: sometimes"));
}

TEST(ConfigLoader, TheOffsetsSplitAfterTheAlarmIsOnByDefault) {
    EXPECT_TRUE(parse_config(prototype_text(), "test.yaml").engine.learning_offset_split);
    EXPECT_TRUE(parse_config(with_line("    flow_offset_split: [^\n]*", ""), "test.yaml")
                    .engine.learning_offset_split);
    EXPECT_FALSE(
        parse_config(with_line("flow_offset_split: true", "flow_offset_split: false"), "test.yaml")
            .engine.learning_offset_split);
    const auto e = error_of(with_line("flow_offset_split: true", "flow_offset_split: half"));
    EXPECT_EQ(e.key(), "detector.learning.flow_offset_split");
    EXPECT_EQ(e.where().line,
              line_of(with_line("flow_offset_split: true", "flow_offset_split: half"),
                      "flow_offset_split: half"));
}

TEST(ConfigLoader, TheSignalChecksSettlingAndStuckKeysHaveDefaultsAndRanges) {
    const std::string line =
        "h_out: {min: -0.5, max: 7.5, max_step: 1.0, spike_samples: 5, stuck_samples: 85";
    const std::string pattern =
        "h_out: \\{min: -0\\.5, max: 7\\.5, max_step: 1\\.0, spike_samples: 5, stuck_samples: 85";
    const auto d = parse_config(prototype_text(), "test.yaml").engine.checks[3];
    EXPECT_DOUBLE_EQ(d.settle_fraction, 0.1);
    EXPECT_EQ(d.settle_changes, 4);
    EXPECT_DOUBLE_EQ(d.stuck_live_run_factor, 2.0);
    EXPECT_DOUBLE_EQ(d.learn_time_constant_samples, 1000.0);
    const auto c = parse_config(
        with_line(pattern, line + ", settle_fraction: 0.05, settle_changes: 6, "
                                  "stuck_live_run_factor: 3, learn_time_constant_samples: 500"),
        "test.yaml");
    const auto& h = c.engine.checks[3];
    EXPECT_DOUBLE_EQ(h.settle_fraction, 0.05);
    EXPECT_EQ(h.settle_changes, 6);
    EXPECT_DOUBLE_EQ(h.stuck_live_run_factor, 3.0);
    EXPECT_DOUBLE_EQ(h.learn_time_constant_samples, 500.0);
    // More changes than the validator keeps, a factor below one, a fraction above one: refused.
    for (const std::string bad : {"settle_changes: 17", "stuck_live_run_factor: 0.5",
                                  "settle_fraction: 1.5", "learn_time_constant_samples: 0"}) {
        const std::string text = with_line(pattern, line + ", " + bad);
        const auto e = error_of(text);
        EXPECT_EQ(e.key(), "detector.checks.h_out." + bad.substr(0, bad.find(':'))) << bad;
        EXPECT_EQ(e.where().line, line_of(text, bad)) << bad;
    }
}

TEST(ConfigLoader, PositionsMustIncrease) {
    const auto e = error_of(with_line("\\{real_m: 32\\.45, equivalent_m: 42\\.0\\}",
                                      "{real_m: 12.0, equivalent_m: 42.0}"));
    EXPECT_EQ(e.key(), "pipe.positions[2].real_m");
    EXPECT_THAT(e.what(), HasSubstr("must increase"));
}

TEST(ConfigLoader, DuplicateValveName) {
    const auto e = error_of(with_line("name: V-2", "name: V-1"));
    EXPECT_EQ(e.key(), "valves[1].name");
    EXPECT_THAT(e.what(), HasSubstr("configured twice"));
}

TEST(ConfigLoader, UnreadableFileAndEmptyDocument) {
    try {
        (void)load_config("/nonexistent/leakd.yaml");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_THAT(e.what(), HasSubstr("/nonexistent/leakd.yaml: cannot open"));
    }
    EXPECT_THAT(error_of("").what(), HasSubstr("empty"));
    EXPECT_THAT(error_of("- 1\n- 2\n").what(), HasSubstr("must be a mapping"));
}

TEST(ConfigLoader, ThePaperSchemeIsAConfigurationAway) {
    const std::string text = with_line("    enabled: true ", "    enabled: false ");
    auto e = error_of(text);  // an adaptive threshold without learning is refused
    EXPECT_EQ(e.key(), "detector.learning");
    EXPECT_THAT(e.what(), HasSubstr("need learning.enabled: true"));
    const auto c = load_config(
        std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml",
        {"detector.learning.enabled=false", "detector.learning.adaptive_threshold=false",
         "detector.friction_law.model=scalar", "detector.isolation.method=exact"});
    EXPECT_FALSE(c.engine.learning);
    EXPECT_EQ(c.engine.isolation_method, leakd::core::IsolationMethod::exact);
    EXPECT_EQ(c.engine.friction_law, leakd::core::FrictionLaw::Kind::constant);
}

TEST(ConfigLoader, OverridesAreCheckedLikeTheFile) {
    const std::string path = std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml";
    try {
        (void)load_config(path, {"detector.correlation.lambda=2"});
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.key(), "detector.correlation.lambda");
        EXPECT_THAT(e.what(), HasSubstr("out of range"));
    }
    EXPECT_THROW((void)load_config(path, {"detector.reaches.x=3"}), ConfigError);
    EXPECT_THROW((void)load_config(path, {"no_equals_sign"}), ConfigError);
    EXPECT_THROW((void)load_config(path, {"detector.lambda=[1"}), ConfigError);
    EXPECT_EQ(load_config(path, {"detector.correlation.shifts=4"}).engine.correlation_shifts, 4);
}

TEST(ConfigLoader, NonFiniteNumbersAreRefused) {
    const auto e = error_of(with_line("filter_alpha: 0\\.95", "filter_alpha: .nan"));
    EXPECT_EQ(e.key(), "detector.filter_alpha");
    EXPECT_THAT(e.what(), HasSubstr("finite"));
}

}  // namespace
