// The journal's lines for the balance guard: held (with the hold's length), resumed, and
// nothing when the alarm releases it.

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include "leakd/config/config.hpp"
#include "leakd/daemon/journal_sink.hpp"

using testing::HasSubstr;
using testing::Not;

namespace {

/// spdlog's default logger into a string for the test's lifetime.
struct CapturedLog {
    std::ostringstream text;
    std::shared_ptr<spdlog::logger> previous = spdlog::default_logger();
    CapturedLog() {
        auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(text);
        spdlog::set_default_logger(std::make_shared<spdlog::logger>("journal-test", sink));
    }
    ~CapturedLog() { spdlog::set_default_logger(previous); }
    CapturedLog(const CapturedLog&) = delete;
    CapturedLog& operator=(const CapturedLog&) = delete;
};

leakd::daemon::Snapshot monitoring(double t_s, bool held) {
    leakd::daemon::Snapshot s;
    s.t_s = t_s;
    s.estimate.t_s = t_s;
    s.estimate.state = leakd::core::EngineState::monitoring;
    s.estimate.learning_held = held;
    return s;
}

TEST(JournalSink, TheBalanceGuardsHoldAndReleaseAreJournalled) {
    const auto config =
        leakd::common::load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype-sim.yaml");
    leakd::daemon::JournalSink journal(config, {});
    CapturedLog log;
    journal.on_snapshot(monitoring(100.0, false));
    journal.on_snapshot(monitoring(100.1, true));
    EXPECT_THAT(log.text.str(), HasSubstr("leak-free learning held at t = 100.1 s"));
    // The hold's length is the configured one (600 s in prototype-sim.yaml).
    EXPECT_THAT(log.text.str(), HasSubstr("held for up to 600 s"));
    journal.on_snapshot(monitoring(100.2, true));  // still held: no second line
    journal.on_snapshot(monitoring(160.0, false));
    EXPECT_THAT(log.text.str(), HasSubstr("leak-free learning resumed at t = 160.0 s"));
    const auto lines = [&] {
        const std::string t = log.text.str();
        return std::count(t.begin(), t.end(), '\n');
    };
    EXPECT_EQ(lines(), 2);

    // Held, then the alarm: the state's line and the alarm's, no "resumed".
    journal.on_snapshot(monitoring(200.0, true));
    auto alarm = monitoring(210.0, false);
    alarm.estimate.state = leakd::core::EngineState::leak;
    journal.on_snapshot(alarm);
    const std::string after = log.text.str();
    EXPECT_THAT(after.substr(after.find("t = 200.0 s")), Not(HasSubstr("resumed")));
    EXPECT_THAT(after, HasSubstr("state MONITORING -> LEAK"));
}

}  // namespace
