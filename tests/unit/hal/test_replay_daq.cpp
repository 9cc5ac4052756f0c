// ReplayDaq: a recording through the Daq interface; bad input gives a clear error and no crash.

#include <cmath>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hal_test_support.hpp"
#include "leakd/hal/input_conversion.hpp"
#include "leakd/hal/replay_daq.hpp"

namespace {

using leakd::hal::DaqError;
using leakd::hal::InputFrame;
using leakd::hal::IoStatus;
using leakd::hal::OutputFrame;
using leakd::hal::ReplayDaq;
using testing::HasSubstr;

constexpr double dt = 0.118;

std::string recording(int n) {
    std::ostringstream s;
    s.precision(12);
    s << "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,state\n";
    for (int k = 0; k < n; ++k)
        s << 10.0 + k * dt << ",0.0046,0.0045,4.5,1.2,MONITORING\n";
    return s.str();
}

TEST(ReplayDaq, PlaysTheRecordingAsEngineeringValuesWithItsTimes) {
    leakd::test::TempDir d;
    ReplayDaq daq(d.write("a.csv", recording(25)), dt);
    EXPECT_EQ(daq.driver(), "replay");
    daq.configure();
    daq.activate(OutputFrame{});
    InputFrame in;
    int n = 0;
    while (!daq.exhausted()) {
        const auto r = daq.read(in);
        ASSERT_TRUE(r.ok()) << daq.last_error();
        EXPECT_TRUE(in.engineering);
        EXPECT_NEAR(in.t_s, 10.0 + n * dt, 1e-9);
        EXPECT_DOUBLE_EQ(in.values[0], 0.0046);
        EXPECT_DOUBLE_EQ(in.values[3], 1.2);
        EXPECT_TRUE(daq.write(OutputFrame{}).ok());
        ++n;
    }
    EXPECT_EQ(n, 25);
    // Past the end: a failed read, not a crash.
    EXPECT_EQ(daq.read(in).status, IoStatus::failed);
    EXPECT_THAT(daq.last_error(), HasSubstr("no more samples after 25 rows"));
    EXPECT_EQ(daq.counters().reads, 26u);
    daq.deactivate(OutputFrame{});
    EXPECT_FALSE(daq.reopen());
}

// Two recordings joined (or a corrupt time): a jump beyond daq.replay.max_gap_s stops the replay
// with the line, instead of replaying the jump as missing samples for as long as it lasts.
TEST(ReplayDaq, AJumpBeyondTheLongestGapStopsTheReplayNamingTheLine) {
    std::ostringstream s;
    s.precision(12);
    s << "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m\n";
    for (int k = 0; k < 5; ++k)
        s << k * dt << ",0.0046,0.0045,4.5,1.2\n";
    s << "1e9,0.0046,0.0045,4.5,1.2\n";
    leakd::test::TempDir d;
    ReplayDaq daq(d.write("joined.csv", s.str()), dt, false, 60.0);
    daq.configure();
    InputFrame in;
    for (int k = 0; k < 5; ++k)
        ASSERT_TRUE(daq.read(in).ok()) << daq.last_error();
    EXPECT_EQ(daq.read(in).status, IoStatus::bad_input);
    EXPECT_THAT(daq.last_error(), HasSubstr("joined.csv:7: t_s: the time jumps by 1e+09 s"));
    EXPECT_THAT(daq.last_error(), HasSubstr("daq.replay.max_gap_s, 60 s"));
    EXPECT_FALSE(daq.exhausted());
}

// Real recorders jitter and miss samples (tests/data/whut-bench: ±5 %, doubled periods): each
// row's own time is used, and a period beyond 1.5 of the file's is a gap of failed samples.
TEST(ReplayDaq, JitterIsKeptAndADoubledPeriodIsAFailedSample) {
    std::ostringstream s;
    s.precision(12);
    s << "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m\n";
    const double times[] = {0.0, 0.104, 0.199, 0.303, 0.398, 0.598, 0.701, 0.796, 1.096, 1.2};
    for (double t : times)
        s << t << ",0.0046,0.0045,4.5,1.2\n";
    leakd::test::TempDir d;
    ReplayDaq daq(d.write("j.csv", s.str()), 0.118);
    ReplayDaq jittered(d.write("j.csv", s.str()), 0.1);
    EXPECT_THROW(daq.configure(), DaqError);  // the period is the file's, checked as before
    jittered.configure();
    InputFrame in;
    std::vector<double> got;
    std::vector<bool> failed;
    while (!jittered.exhausted()) {
        ASSERT_TRUE(jittered.read(in).ok()) << jittered.last_error();
        got.push_back(in.t_s);
        failed.push_back(in.status[0] == leakd::core::ChannelStatus::daq_error);
        if (failed.back()) {
            for (std::size_t i = 0; i < leakd::hal::input_count; ++i) {
                EXPECT_EQ(in.status[i], leakd::core::ChannelStatus::daq_error);
                EXPECT_TRUE(std::isnan(in.values[i]));
            }
        }
    }
    // The period is 1.2 s over 12 periods (a doubled interval counts twice): 0.1 s. 0.398 →
    // 0.598: one missing sample; 0.796 → 1.096: two.
    EXPECT_NEAR(jittered.period_s(), 0.1, 1e-12);
    const std::vector<double> expected_t = {0.0,   0.104, 0.199, 0.303, 0.398, 0.498, 0.598,
                                            0.701, 0.796, 0.896, 0.996, 1.096, 1.2};
    ASSERT_EQ(got.size(), expected_t.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
        EXPECT_NEAR(got[i], expected_t[i], 1e-3) << i;
        EXPECT_EQ(failed[i], i == 5 || i == 9 || i == 10) << i;
    }
    EXPECT_EQ(jittered.counters().missing_samples, 3u);
}

TEST(ReplayDaq, ItsSamplesConvertToTheEnginesSample) {
    leakd::test::TempDir d;
    ReplayDaq daq(d.write("b.csv", recording(3)), dt);
    daq.configure();
    InputFrame in;
    ASSERT_TRUE(daq.read(in).ok());
    leakd::hal::ConvertedInput out;
    leakd::hal::InputConversion(leakd::test::prototype_config().daq).convert(in, 0.0, out);
    EXPECT_DOUBLE_EQ(out.sample.t_s, 10.0);
    EXPECT_DOUBLE_EQ(out.sample.h_in_m, 4.5);
    for (auto s : out.sample.status)
        EXPECT_EQ(s, leakd::core::ChannelStatus::ok);
}

TEST(ReplayDaq, ABadRowMidFileStopsTheReplayNamingLineAndColumn) {
    leakd::test::TempDir d;
    std::string text = recording(30);
    text += "13.658,0.0046,0.0045,oops,1.2,LEAK\n";
    text += "13.776,0.0046,0.0045,4.5,1.2,LEAK\n";  // never reached
    ReplayDaq daq(d.write("c.csv", text), dt);
    daq.configure();
    InputFrame in;
    int ok = 0;
    leakd::hal::IoResult r;
    while (!daq.exhausted()) {
        r = daq.read(in);
        if (!r.ok()) break;
        ++ok;
    }
    EXPECT_EQ(ok, 30);
    EXPECT_EQ(r.status, IoStatus::bad_input);
    EXPECT_THAT(daq.last_error(), HasSubstr("c.csv:32:4: h_in_m: 'oops' is not a number"));
    EXPECT_EQ(daq.read(in).status, IoStatus::bad_input);  // and it stays stopped
}

TEST(ReplayDaq, ConfigureRefusesBadFilesWithTheReadersMessage) {
    leakd::test::TempDir d;
    auto message = [&](const std::string& path) {
        ReplayDaq daq(path, dt);
        try {
            daq.configure();
        } catch (const DaqError& e) {
            return std::string(e.what());
        }
        ADD_FAILURE() << "configure() accepted " << path;
        return std::string();
    };
    EXPECT_THAT(message(d.path("absent.csv")), HasSubstr("cannot open the file"));
    EXPECT_THAT(message(d.write("h.csv", "t_s,q_in_m3s\n")), HasSubstr("'q_out_m3s' is missing"));
}

TEST(ReplayDaq, APeriodMismatchIsRefusedAtConfigure) {
    leakd::test::TempDir d;
    ReplayDaq daq(d.write("p.csv", recording(20)), 0.1);
    try {
        daq.configure();
        FAIL() << "accepted a 0.118 s recording for a 0.1 s configuration";
    } catch (const DaqError& e) {
        EXPECT_THAT(e.what(), HasSubstr("0.118 s"));
        EXPECT_THAT(e.what(), HasSubstr("configured 0.1 s"));
    }
}

TEST(ReplayDaq, ABadFirstRowIsRefusedAtConfigure) {
    leakd::test::TempDir d;
    ReplayDaq daq(d.write("f.csv", "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m\n0,NaN,1,1,1\n"), dt);
    EXPECT_THROW(daq.configure(), DaqError);
    ReplayDaq none("", dt);
    EXPECT_THROW(none.configure(), DaqError);
    InputFrame in;
    EXPECT_EQ(none.read(in).status, IoStatus::bad_input);  // read before configure: no crash
}

}  // namespace
