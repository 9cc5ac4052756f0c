// leakctl's lines as an operator reads them: the position's uncertainty is the 95 % confidence
// half-width when the daemon has one, else the spread of the running estimate, named as such.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd/ctl/formatting.hpp"

using leakd::ctl::event_line;
using leakd::ctl::status_table;
using leakd::protocol::json;
using testing::HasSubstr;
using testing::Not;

namespace {

json isolation(const json& ci95) {
    return {{"type", "isolation"},
            {"t_s", 720.0},
            {"alarm_t_s", 614.2},
            {"position_m", 20.31},
            {"position_std_m", 0.021},
            {"position_ci95_m", ci95},
            {"position_real_m", 20.31},
            {"leak_flow_m3s", 9.8e-5},
            {"leak_flow_balance_m3s", 9.7e-5},
            {"friction_frozen", 0.0212}};
}

TEST(LeakctlFormatting, TheIsolationEventGivesTheConfidenceInterval) {
    const std::string line = event_line(isolation(0.774));
    EXPECT_THAT(line, HasSubstr("ISOLATED: 20.31 m equivalent"));
    EXPECT_THAT(line, HasSubstr("+- 0.77 m (95 %)"));
    EXPECT_THAT(line, Not(HasSubstr("0.02")));
}

TEST(LeakctlFormatting, WithoutAnIntervalTheSpreadIsNamedAsSuch) {
    // Before two batches of steady data, or with the paper's isolation methods: null.
    const std::string line = event_line(isolation(nullptr));
    EXPECT_THAT(line, HasSubstr("spread 0.02 m"));
    EXPECT_THAT(line, Not(HasSubstr("95 %")));
}

TEST(LeakctlFormatting, TheStatusIsolationRowGivesTheConfidenceInterval) {
    json iso = isolation(0.5);
    iso["settled"] = true;
    const json status = {{"state", "ISOLATED"}, {"t_s", 800.0}, {"isolation", iso}};
    EXPECT_THAT(status_table(status), HasSubstr("+- 0.50 m (95 %)"));
}

TEST(LeakctlFormatting, TheStatusMqttRowCountsTheDroppedEstimates) {
    const json off = {{"state", "MONITORING"}, {"t_s", 10.0}};
    EXPECT_THAT(status_table(off), Not(HasSubstr("mqtt")));
    const json on = {{"state", "MONITORING"},
                     {"t_s", 10.0},
                     {"mqtt",
                      {{"connected", false},
                       {"broker", "broker.example:1883"},
                       {"delivered", 3},
                       {"spooled", 2},
                       {"estimates_dropped", 41},
                       {"last_error", "Connection refused"}}}};
    EXPECT_THAT(status_table(on),
                HasSubstr("NOT connected to broker.example:1883, 3 delivered, 2 spooled, 41 "
                          "estimates dropped (Connection refused)"));
}

TEST(LeakctlFormatting, TheStatusShowsTheTemperaturesWhenTheyAreRead) {
    json status = {{"state", "MONITORING"},
                   {"t_s", 10.0},
                   {"measured", {{"q_in_m3s", 4.9e-3}, {"t_in_c", nullptr}, {"t_out_c", nullptr}}}};
    EXPECT_THAT(status_table(status), Not(HasSubstr("temperature")));
    status["measured"]["t_in_c"] = 18.25;
    const std::string table = status_table(status);
    EXPECT_THAT(table, HasSubstr("temperature"));
    EXPECT_THAT(table, HasSubstr("18.25 degC"));
    // The outlet's, not read: a dash in its column (%-18s after the inlet's).
    EXPECT_THAT(table, HasSubstr("18.25 degC         -"));
}

TEST(LeakctlFormatting, TheStatusSaysWhenTheLeakFreeLearningIsHeld) {
    json status = {{"state", "MONITORING"},
                   {"t_s", 10.0},
                   {"detector", {{"phi", -1e-9}, {"threshold", -5e-9}, {"learning_held", false}}}};
    EXPECT_THAT(status_table(status), Not(HasSubstr("learning")));
    status["detector"]["learning_held"] = true;
    EXPECT_THAT(status_table(status),
                HasSubstr("held: the meters' balance stepped beyond its learnt noise"));
    // A daemon without the field: nothing.
    status["detector"].erase("learning_held");
    EXPECT_THAT(status_table(status), Not(HasSubstr("learning")));
}

}  // namespace
