// The valve-test rules of docs/protocol.md: what opens, what is refused, what closes by itself.

#include <cmath>

#include <gtest/gtest.h>

#include "leakd/config/daq_config.hpp"
#include "leakd/daemon/valve_control.hpp"

using namespace leakd;
using core::EngineState;
using daemon::RtCommand;
using daemon::RtRefusal;
using daemon::SafeReason;
using daemon::ValveChange;

namespace {

common::DaqConfig two_valves() {
    common::DaqConfig d;
    common::DaqOutputConfig a;
    a.valve = "V-1";
    a.channel = 0;
    common::DaqOutputConfig b = a;
    b.valve = "V-2";
    b.channel = 1;
    d.outputs = {a, b};
    return d;
}

RtCommand open(std::uint8_t output, double percent, std::uint64_t cycles) {
    RtCommand c;
    c.output = output;
    c.open_percent = percent;
    c.duration_cycles = cycles;
    return c;
}

struct Rig {
    common::DaqConfig cfg = two_valves();
    hal::ValveOutputs outputs{cfg};
    daemon::ValveControl v{outputs, 0.5};
};

TEST(ValveControl, OpensForItsDurationThenClosesByItself) {
    Rig r;
    const auto res =
        r.v.apply(open(0, 100, 10), EngineState::monitoring, false, SafeReason::none, 100, 50.0);
    ASSERT_TRUE(res.ok);
    EXPECT_DOUBLE_EQ(res.expires_t_s, 55.0);  // 10 cycles of 0.5 s
    EXPECT_DOUBLE_EQ(r.v.percent()[0], 100.0);
    daemon::Snapshot s;
    s.cycle = 100;
    s.t_s = 50.0;
    r.v.report(s);
    EXPECT_EQ(s.valve_change[0], ValveChange::command);
    EXPECT_DOUBLE_EQ(s.valve_expires_t_s[0], 55.0);
    EXPECT_TRUE(std::isnan(s.valve_expires_t_s[1]));
    r.v.expire(109);
    EXPECT_DOUBLE_EQ(r.v.percent()[0], 100.0);
    r.v.expire(110);
    EXPECT_DOUBLE_EQ(r.v.percent()[0], 0.0);
    r.v.report(s);
    EXPECT_EQ(s.valve_change[0], ValveChange::expired);
    r.v.report(s);
    EXPECT_EQ(s.valve_change[0], ValveChange::none);  // reported once
}

TEST(ValveControl, OpeningIsRefusedWhenItWouldMisleadOrIsUnsafe) {
    Rig r;
    auto refusal = [&](EngineState st, bool latched, SafeReason safe) {
        return r.v.apply(open(0, 50, 10), st, latched, safe, 1, 0.5).refusal;
    };
    EXPECT_EQ(refusal(EngineState::leak, true, SafeReason::none), RtRefusal::alarm_active);
    EXPECT_EQ(refusal(EngineState::isolated, true, SafeReason::none), RtRefusal::alarm_active);
    EXPECT_EQ(refusal(EngineState::fault, true, SafeReason::none), RtRefusal::alarm_active);
    EXPECT_EQ(refusal(EngineState::starting, false, SafeReason::none), RtRefusal::starting);
    EXPECT_EQ(refusal(EngineState::fault, false, SafeReason::none), RtRefusal::fault);
    EXPECT_EQ(refusal(EngineState::monitoring, false, SafeReason::daq_failures),
              RtRefusal::outputs_safe);
    EXPECT_EQ(refusal(EngineState::monitoring, false, SafeReason::none), RtRefusal::none);
    EXPECT_DOUBLE_EQ(r.v.percent()[0], 50.0);
    EXPECT_EQ(r.v.apply(open(7, 50, 10), EngineState::monitoring, false, SafeReason::none, 1, 0.5)
                  .refusal,
              RtRefusal::no_output);
}

TEST(ValveControl, ClosingIsAlwaysAcceptedAlsoDuringAnAlarm) {
    Rig r;
    ASSERT_TRUE(
        r.v.apply(open(0, 100, 1000), EngineState::monitoring, false, SafeReason::none, 1, 0).ok);
    ASSERT_TRUE(
        r.v.apply(open(1, 30, 1000), EngineState::monitoring, false, SafeReason::none, 1, 0).ok);
    // The alarm comes; the operator closes V-1 only.
    const auto c = r.v.apply(open(0, 0, 0), EngineState::isolated, true, SafeReason::none, 5, 2.5);
    EXPECT_TRUE(c.ok);
    EXPECT_DOUBLE_EQ(r.v.percent()[0], 0.0);
    EXPECT_DOUBLE_EQ(r.v.percent()[1], 30.0);
    RtCommand all = open(0, 0, 0);
    all.all_outputs = true;
    EXPECT_TRUE(r.v.apply(all, EngineState::isolated, true, SafeReason::none, 6, 3).ok);
    EXPECT_DOUBLE_EQ(r.v.percent()[1], 0.0);
    r.v.expire(5000);  // nothing pending any more
    daemon::Snapshot s;
    r.v.report(s);
    EXPECT_TRUE(std::isnan(s.valve_expires_t_s[0]));
    RtCommand open_all = open(0, 10, 10);
    open_all.all_outputs = true;
    EXPECT_FALSE(r.v.apply(open_all, EngineState::monitoring, false, SafeReason::none, 7, 3).ok);
}

TEST(ValveControl, GoingSafeEndsEveryTest) {
    Rig r;
    ASSERT_TRUE(
        r.v.apply(open(0, 100, 1000), EngineState::monitoring, false, SafeReason::none, 1, 0).ok);
    r.v.go_safe();
    EXPECT_DOUBLE_EQ(r.v.percent()[0], r.outputs.safe_percent(0));
    daemon::Snapshot s;
    s.cycle = 2;
    r.v.report(s);
    EXPECT_EQ(s.valve_change[0], ValveChange::safe);
    EXPECT_TRUE(std::isnan(s.valve_expires_t_s[0]));
    r.v.expire(2000);
    r.v.report(s);
    EXPECT_EQ(s.valve_change[0], ValveChange::none);  // no late "expired" after going safe
}

}  // namespace
