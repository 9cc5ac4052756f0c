// The conversion chain: counts → volts → mA → engineering units and back within one LSB;
// NAMUR NE 43 classes at their edges; valve drives % → mA → volts, clamped, and back.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "hal_test_support.hpp"
#include "leakd/hal/input_conversion.hpp"
#include "leakd/hal/linear_converter.hpp"
#include "leakd/hal/namur.hpp"
#include "leakd/hal/valve_outputs.hpp"

namespace {

using leakd::core::Channel;
using leakd::core::ChannelStatus;
using leakd::hal::classify_namur;
using leakd::hal::ConvertedInput;
using leakd::hal::InputConversion;
using leakd::hal::InputFrame;
using leakd::hal::LinearConverter;
using leakd::hal::ValveOutputs;

TEST(Conversions, CountsToEngineeringAndBackWithinOneLsb) {
    const auto cfg = leakd::test::prototype_config().daq;
    const InputConversion conv(cfg);
    const LinearConverter adc(65535, cfg.ai_span.min_v, cfg.ai_span.max_v);
    for (std::size_t i = 0; i < 4; ++i) {
        const auto c = static_cast<Channel>(i);
        const double lo = cfg.inputs[i].at_4ma, hi = cfg.inputs[i].at_20ma;
        // One count in engineering units: LSB volts / (V per mA) / 16 mA · span.
        const double lsb_value = adc.lsb_v() / cfg.inputs[i].volts_per_ma / 16.0 * (hi - lo);
        for (int k = 0; k <= 100; ++k) {
            const double value = lo + (hi - lo) * k / 100.0;
            const double ma = conv.value_to_ma(c, value);
            const std::uint32_t counts = adc.to_counts(conv.ma_to_volts(c, ma));
            const double back = conv.ma_to_value(c, conv.volts_to_ma(c, adc.to_volts(counts)));
            EXPECT_LE(std::abs(back - value), lsb_value) << "channel " << i << " value " << value;
            // And counts → value → counts is exact.
            const double v2 = conv.ma_to_value(c, conv.volts_to_ma(c, adc.to_volts(counts)));
            EXPECT_EQ(adc.to_counts(conv.ma_to_volts(c, conv.value_to_ma(c, v2))), counts);
        }
    }
}

TEST(Conversions, ConvertFillsTheSampleWithValuesStatusAndCurrents) {
    const auto cfg = leakd::test::prototype_config().daq;
    const InputConversion conv(cfg);
    InputFrame f;
    f.volts = {3.0, 1.0, 5.0, 0.0};  // 12 mA, 4 mA, 20 mA, 0 mA (250 Ω)
    ConvertedInput out;
    conv.convert(f, 1.5, out);
    EXPECT_DOUBLE_EQ(out.sample.t_s, 1.5);
    EXPECT_NEAR(out.sample.q_in_m3s, 0.003, 1e-12);
    EXPECT_NEAR(out.sample.q_out_m3s, 0.0, 1e-12);
    EXPECT_NEAR(out.sample.h_in_m, 7.0, 1e-12);
    EXPECT_NEAR(out.ma[0], 12.0, 1e-12);
    EXPECT_EQ(out.sample.status[0], ChannelStatus::ok);
    EXPECT_EQ(out.sample.status[1], ChannelStatus::ok);
    EXPECT_EQ(out.sample.status[2], ChannelStatus::ok);
    EXPECT_EQ(out.sample.status[3], ChannelStatus::open_loop);
}

TEST(Conversions, EngineeringFramesPassThroughWithTheirTime) {
    const auto cfg = leakd::test::prototype_config().daq;
    const InputConversion conv(cfg);
    InputFrame f;
    f.engineering = true;
    f.t_s = 42.0;
    f.values = {0.0046, 0.0045, 4.5, std::numeric_limits<double>::quiet_NaN()};
    ConvertedInput out;
    conv.convert(f, 0.0, out);
    EXPECT_DOUBLE_EQ(out.sample.t_s, 42.0);
    EXPECT_DOUBLE_EQ(out.sample.q_in_m3s, 0.0046);
    EXPECT_DOUBLE_EQ(out.sample.h_in_m, 4.5);
    EXPECT_TRUE(std::isnan(out.ma[0]));
    EXPECT_EQ(out.sample.status[2], ChannelStatus::ok);
    EXPECT_EQ(out.sample.status[3], ChannelStatus::not_finite);
}

TEST(Conversions, FailedReadMarksEveryChannel) {
    ConvertedInput out;
    InputConversion::mark_failed(3.0, out);
    for (auto s : out.sample.status)
        EXPECT_EQ(s, ChannelStatus::daq_error);
    EXPECT_TRUE(std::isnan(out.sample.q_in_m3s));
}

TEST(Namur, ThresholdsAtTheirEdges) {
    const leakd::common::NamurThresholds t;  // 3.6 / 3.8 / 20.5 / 21
    const double e = 1e-9;
    EXPECT_EQ(classify_namur(0.0, t), ChannelStatus::open_loop);
    EXPECT_EQ(classify_namur(3.6 - e, t), ChannelStatus::open_loop);
    EXPECT_EQ(classify_namur(3.6, t), ChannelStatus::saturated);
    EXPECT_EQ(classify_namur(3.8 - e, t), ChannelStatus::saturated);
    EXPECT_EQ(classify_namur(3.8, t), ChannelStatus::ok);
    EXPECT_EQ(classify_namur(4.0, t), ChannelStatus::ok);
    EXPECT_EQ(classify_namur(20.0, t), ChannelStatus::ok);
    EXPECT_EQ(classify_namur(20.5, t), ChannelStatus::ok);
    EXPECT_EQ(classify_namur(20.5 + e, t), ChannelStatus::saturated);
    EXPECT_EQ(classify_namur(21.0, t), ChannelStatus::saturated);
    EXPECT_EQ(classify_namur(21.0 + e, t), ChannelStatus::short_circuit);
    EXPECT_EQ(classify_namur(std::numeric_limits<double>::quiet_NaN(), t),
              ChannelStatus::not_finite);
}

TEST(Namur, ConfiguredThresholdsAreUsed) {
    leakd::common::NamurThresholds t;
    t.open_loop_below_ma = 3.0;
    t.short_above_ma = 22.0;
    EXPECT_EQ(classify_namur(3.2, t), ChannelStatus::saturated);
    EXPECT_EQ(classify_namur(21.5, t), ChannelStatus::saturated);
    EXPECT_EQ(classify_namur(22.5, t), ChannelStatus::short_circuit);
}

TEST(Namur, ThroughTheAdcAnOpenLoopAndAShortAreSeen) {
    // 0 mA and a short at the supply's limit (25 mA) through the prototype's chain.
    const auto cfg = leakd::test::prototype_config().daq;
    const InputConversion conv(cfg);
    const LinearConverter adc(65535, -10.0, 10.0);
    InputFrame f;
    f.volts = {adc.to_volts(adc.to_counts(0.0)), adc.to_volts(adc.to_counts(25.0 * 0.25)),
               adc.to_volts(adc.to_counts(3.7 * 0.25)), adc.to_volts(adc.to_counts(20.6 * 0.25))};
    ConvertedInput out;
    conv.convert(f, 0.0, out);
    EXPECT_EQ(out.sample.status[0], ChannelStatus::open_loop);
    EXPECT_EQ(out.sample.status[1], ChannelStatus::short_circuit);
    EXPECT_EQ(out.sample.status[2], ChannelStatus::saturated);
    EXPECT_EQ(out.sample.status[3], ChannelStatus::saturated);
}

TEST(ValveOutputs, PercentToMilliampsToVoltsClampedAndBack) {
    const auto cfg = leakd::test::prototype_config().daq;
    const ValveOutputs out(cfg);
    ASSERT_EQ(out.count(), 2u);
    EXPECT_EQ(out.index_of("V-1"), 0u);
    EXPECT_EQ(out.index_of("V-2"), 1u);
    EXPECT_EQ(out.index_of("V-3"), ValveOutputs::npos);
    EXPECT_DOUBLE_EQ(out.percent_to_ma(0, 0.0), 4.0);
    EXPECT_DOUBLE_EQ(out.percent_to_ma(0, 50.0), 12.0);
    EXPECT_DOUBLE_EQ(out.percent_to_ma(0, 100.0), 20.0);
    EXPECT_DOUBLE_EQ(out.percent_to_volts(0, 0.0), 2.0);  // 0.5 V/mA
    EXPECT_DOUBLE_EQ(out.percent_to_volts(0, 100.0), 10.0);
    EXPECT_DOUBLE_EQ(out.percent_to_volts(0, 150.0), 10.0);        // clipped to 100 %
    EXPECT_DOUBLE_EQ(out.percent_to_volts(0, -20.0), 2.0);         // clipped to 0 %
    EXPECT_DOUBLE_EQ(out.percent_to_volts(0, std::nan("")), 2.0);  // NaN: the safe opening
    EXPECT_DOUBLE_EQ(out.ma_to_volts(0, 25.0), 10.0);              // the clamp
    for (double p = 0.0; p <= 100.0; p += 12.5)
        EXPECT_NEAR(ValveOutputs::ma_to_percent(out.volts_to_ma(0, out.percent_to_volts(0, p))), p,
                    1e-12);
}

TEST(ValveOutputs, TheSafeFrameHoldsEveryOutputAtItsSafeOpening) {
    auto cfg = leakd::test::prototype_config().daq;
    cfg.outputs[1].safe_open_percent = 100.0;
    const ValveOutputs out(cfg);
    EXPECT_EQ(out.safe().count, 2u);
    EXPECT_DOUBLE_EQ(out.safe().volts[0], 2.0);
    EXPECT_DOUBLE_EQ(out.safe().volts[1], 10.0);
    leakd::hal::OutputFrame f;
    out.fill(f, {50.0, 25.0});
    EXPECT_EQ(f.count, 2u);
    EXPECT_DOUBLE_EQ(f.volts[0], 6.0);
    EXPECT_DOUBLE_EQ(f.volts[1], 4.0);
    out.set(f, 1, 100.0);
    EXPECT_DOUBLE_EQ(f.volts[1], 10.0);
}

TEST(LinearConverter, RoundsAndClipsToTheRails) {
    const LinearConverter adc(65535, -10.0, 10.0);
    EXPECT_EQ(adc.to_counts(-10.0), 0u);
    EXPECT_EQ(adc.to_counts(-20.0), 0u);
    EXPECT_EQ(adc.to_counts(10.0), 65535u);
    EXPECT_EQ(adc.to_counts(20.0), 65535u);
    EXPECT_EQ(adc.to_counts(std::nan("")), 0u);
    EXPECT_NEAR(adc.to_volts(adc.to_counts(1.234)), 1.234, adc.lsb_v() / 2 + 1e-12);
}

}  // namespace
