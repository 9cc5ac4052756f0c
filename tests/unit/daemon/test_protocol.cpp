// The socket protocol's encoding and its strict decoding (docs/protocol.md).

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd/protocol/protocol.hpp"

namespace protocol = leakd::protocol;
using protocol::json;
using testing::HasSubstr;

namespace {

protocol::Request ok(const std::string& line) {
    auto r = protocol::parse_request(line);
    if (auto* e = std::get_if<protocol::RequestError>(&r)) {
        ADD_FAILURE() << line << " -> " << e->message;
        return {};
    }
    return std::get<protocol::Request>(r);
}

protocol::RequestError bad(const std::string& line) {
    auto r = protocol::parse_request(line);
    if (auto* e = std::get_if<protocol::RequestError>(&r)) return *e;
    ADD_FAILURE() << line << " was accepted";
    return {};
}

TEST(Protocol, EveryCommandParses) {
    EXPECT_TRUE(std::holds_alternative<protocol::StatusCommand>(ok(R"({"cmd":"status"})").command));
    EXPECT_TRUE(
        std::get<protocol::StatusCommand>(ok(R"({"cmd":"status","histogram":true})").command)
            .histogram);
    const auto sub = std::get<protocol::SubscribeCommand>(
        ok(R"({"cmd":"subscribe","topics":["estimate","alarm"],"decimation":10})").command);
    EXPECT_EQ(sub.topics,
              protocol::bit(protocol::Topic::estimate) | protocol::bit(protocol::Topic::alarm));
    EXPECT_EQ(sub.decimation, 10);
    const auto all =
        std::get<protocol::SubscribeCommand>(ok(R"({"cmd":"subscribe","topics":["all"]})").command);
    EXPECT_EQ(all.topics, protocol::all_topics);
    const auto v = std::get<protocol::ValveCommand>(
        ok(R"({"cmd":"valve","valve":"V-1","open_percent":100,"duration_s":30,"id":7})").command);
    EXPECT_EQ(v.valve, "V-1");
    EXPECT_DOUBLE_EQ(v.open_percent, 100.0);
    EXPECT_DOUBLE_EQ(v.duration_s.value(), 30.0);
    EXPECT_TRUE(std::holds_alternative<protocol::AckCommand>(ok(R"({"cmd":"ack"})").command));
    EXPECT_TRUE(std::holds_alternative<protocol::RearmCommand>(ok(R"({"cmd":"rearm"})").command));
    EXPECT_TRUE(std::holds_alternative<protocol::UnsubscribeCommand>(
        ok(R"({"cmd":"unsubscribe"})").command));
}

TEST(Protocol, TheIdIsEchoedWhateverItIs) {
    EXPECT_EQ(ok(R"({"cmd":"status","id":"abc"})").id, "abc");
    EXPECT_EQ(ok(R"({"cmd":"status","id":{"n":[1,2]}})").id, json({{"n", {1, 2}}}));
    EXPECT_TRUE(ok(R"({"cmd":"status"})").id.is_null());
    EXPECT_EQ(bad(R"({"cmd":"nope","id":42})").id, 42);
}

TEST(Protocol, GarbageAndMistakesAreErrorsThatSayWhat) {
    EXPECT_THAT(bad("hello").message, HasSubstr("not JSON"));
    EXPECT_THAT(bad("[1,2]").message, HasSubstr("JSON object"));
    EXPECT_THAT(bad(R"({"id":1})").message, HasSubstr("'cmd'"));
    EXPECT_THAT(bad(R"({"cmd":"stat"})").message, HasSubstr("unknown command 'stat'"));
    EXPECT_THAT(bad(R"({"cmd":"status","verbose":true})").message,
                HasSubstr("unknown key 'verbose'"));
    EXPECT_THAT(bad(R"({"cmd":"ack","force":1})").message, HasSubstr("takes none"));
    EXPECT_THAT(bad(R"({"cmd":"subscribe","topics":["estimates"]})").message,
                HasSubstr("unknown topic 'estimates'"));
    EXPECT_THAT(bad(R"({"cmd":"subscribe","decimation":0})").message, HasSubstr("decimation"));
    EXPECT_THAT(bad(R"({"cmd":"valve","open_percent":50})").message, HasSubstr("'valve'"));
    EXPECT_THAT(bad(R"({"cmd":"valve","valve":"V-1"})").message, HasSubstr("'open_percent'"));
    EXPECT_THAT(bad(R"({"cmd":"valve","valve":"V-1","open_percent":101})").message,
                HasSubstr("[0, 100]"));
    EXPECT_THAT(bad(R"({"cmd":"valve","valve":"V-1","open_percent":"50"})").message,
                HasSubstr("number"));
    EXPECT_THAT(bad(R"({"cmd":"valve","valve":"V-1","open_percent":50,"duration_s":-1})").message,
                HasSubstr("positive"));
    EXPECT_THAT(bad("{\"cmd\":\"status\"").message, HasSubstr("syntax error"));
}

TEST(Protocol, RequestsRoundTrip) {
    protocol::ValveCommand v{"V-2", 40.0, 12.5};
    const std::string line = protocol::encode_request(3, v);
    ASSERT_EQ(line.back(), '\n');
    const auto r = ok(line.substr(0, line.size() - 1));
    EXPECT_EQ(r.id, 3);
    const auto back = std::get<protocol::ValveCommand>(r.command);
    EXPECT_EQ(back.valve, "V-2");
    EXPECT_DOUBLE_EQ(back.open_percent, 40.0);
    EXPECT_DOUBLE_EQ(*back.duration_s, 12.5);

    protocol::SubscribeCommand s{
        protocol::bit(protocol::Topic::fault) | protocol::bit(protocol::Topic::log), 5};
    const auto rs = std::get<protocol::SubscribeCommand>(
        ok(protocol::encode_request("x", s).substr(0, protocol::encode_request("x", s).size() - 1))
            .command);
    EXPECT_EQ(rs.topics, s.topics);
    EXPECT_EQ(rs.decimation, 5);
}

TEST(Protocol, EveryMessageHasTypeSeqAndTime) {
    const std::string line = protocol::encode_message(protocol::reply_ok(1), 9, 12.5);
    ASSERT_EQ(line.back(), '\n');
    const auto m = protocol::parse_message(line.substr(0, line.size() - 1));
    ASSERT_TRUE(m);
    EXPECT_EQ((*m)["type"], "reply");
    EXPECT_EQ((*m)["seq"], 9);
    EXPECT_DOUBLE_EQ((*m)["t_s"].get<double>(), 12.5);
    EXPECT_EQ((*m)["ok"], true);

    // NaN has no JSON form: null.
    const auto n =
        protocol::parse_message(protocol::encode_message(protocol::log_event("info", "x"), 1, NAN));
    ASSERT_TRUE(n);
    EXPECT_TRUE((*n)["t_s"].is_null());
}

TEST(Protocol, AFramedBodyIsTheSameObject) {
    const json body = protocol::fault_event("h_out", "open_loop", true);
    const std::string once = protocol::encode_body(body);
    const auto a = protocol::parse_message(protocol::frame_message(once, 4, 1.0));
    ASSERT_TRUE(a);
    json expected = body;
    expected["seq"] = 4;
    expected["t_s"] = 1.0;
    EXPECT_EQ(*a, expected);
    const auto empty = protocol::parse_message(protocol::frame_message("{}", 1, 2.0));
    ASSERT_FALSE(empty);  // no type: not a message, but still valid JSON
    EXPECT_EQ(json::parse(protocol::frame_message("{}", 1, 2.0)), json({{"seq", 1}, {"t_s", 2.0}}));
}

TEST(Protocol, InvalidUtf8FromAClientIsReplacedNotThrown) {
    const std::string bad_bytes = "caf\xc3";
    EXPECT_NO_THROW({
        const auto line =
            protocol::encode_message(protocol::reply_error(nullptr, bad_bytes), 1, 0.0);
        EXPECT_TRUE(protocol::parse_message(line.substr(0, line.size() - 1)));
    });
}

TEST(Protocol, EstimateEventCarriesTheContractsFields) {
    leakd::core::Estimate e;
    e.t_s = 3.0;
    e.q_in_m3s = 4.9e-3;
    e.phi = -1e-9;
    e.state = leakd::core::EngineState::monitoring;
    const json m = protocol::estimate_event(e);
    for (const char* k :
         {"q_in_m3s", "q_out_m3s", "h_in_m", "h_out_m", "q_in_hat_m3s", "q_out_hat_m3s", "r_in_m3s",
          "r_out_m3s", "phi", "threshold", "friction", "state"})
        EXPECT_TRUE(m.contains(k)) << k;
    EXPECT_EQ(m["state"], "MONITORING");
    EXPECT_TRUE(m["h_in_m"].is_null());  // NaN
    for (const char* k : {"alarm_t_s", "phi", "friction_frozen"})
        EXPECT_TRUE(protocol::alarm_event(e).contains(k)) << k;
    for (const char* k : {"position_m", "position_std_m", "position_real_m", "leak_flow_m3s"})
        EXPECT_TRUE(protocol::isolation_event(e).contains(k)) << k;
    const json f = protocol::fault_event("q_in", "open_loop", true);
    EXPECT_EQ(f["channel"], "q_in");
    EXPECT_EQ(f["kind"], "open_loop");
}

}  // namespace
