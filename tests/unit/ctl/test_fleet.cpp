// The fleet view's table (docs/fleet.md "The fleet view"): rows from retained state and status
// messages; offline pipelines; what is not a pipeline's message ignored.

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd/ctl/fleet.hpp"
#include "leakd/ctl/fleet_subscriber.hpp"

using leakd::ctl::FleetTable;
using leakd::protocol::json;
using testing::HasSubstr;

namespace {

TEST(LeakctlFleet, RowsFromStateAndStatus) {
    FleetTable t("leakd");
    t.add("leakd/north/main/state", R"({"type":"state","state":"ISOLATED","unix_time":100.0})");
    t.add("leakd/north/main/status",
          R"({"type":"status","online":true,"unix_time":105.0,"state":"ISOLATED",
              "alarm":{"alarm_t_s":413.7,"acknowledged":false},
              "isolation":{"position_m":20.32,"position_ci95_m":2.59,"settled":true}})");
    t.add("leakd/south/spur/status",
          R"({"type":"status","online":false,"reason":"connection lost","unix_time":50.0})");
    t.add("leakd/south/spur/state", R"({"type":"state","state":"MONITORING","unix_time":40.0})");
    t.add("leakd/north/main/alarm", R"({"type":"alarm"})");  // not retained kinds: ignored
    t.add("other/north/main/state", R"({"state":"LEAK"})");
    t.add("leakd/north/main/extra/state", R"({"state":"LEAK"})");
    t.add("leakd/east/x/state", "not json");
    const auto rows = t.rows();
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].site, "north");
    EXPECT_EQ(rows[0].state, "ISOLATED");
    EXPECT_TRUE(rows[0].online);
    EXPECT_DOUBLE_EQ(rows[0].last_seen_unix, 105.0);
    EXPECT_EQ(rows[1].pipeline, "spur");
    EXPECT_FALSE(rows[1].online);

    const std::string text = leakd::ctl::fleet_text(rows, 110.0);
    EXPECT_THAT(text, HasSubstr("t = 413.7 s"));
    EXPECT_THAT(text, HasSubstr("20.32 m +- 2.59 m (95 %)"));
    EXPECT_THAT(text, HasSubstr("5 s ago"));
    EXPECT_THAT(text, HasSubstr("OFFLINE (connection lost)"));
    const json j = leakd::ctl::fleet_json(rows);
    ASSERT_EQ(j.size(), 2u);
    EXPECT_EQ(j[0]["isolation"]["position_ci95_m"], 2.59);
    EXPECT_EQ(j[1]["online"], false);
    EXPECT_EQ(j[1]["last_seen"], "1970-01-01T00:00:50Z");
}

TEST(LeakctlFleet, TheBrokerOption) {
    leakd::ctl::BrokerOptions o;
    leakd::ctl::parse_broker("broker.example:8883", o);
    EXPECT_EQ(o.host, "broker.example");
    EXPECT_EQ(o.port, 8883);
    leakd::ctl::BrokerOptions d;
    leakd::ctl::parse_broker("10.0.0.2", d);
    EXPECT_EQ(d.port, 1883);
    EXPECT_THROW(leakd::ctl::parse_broker("host:99999", o), std::invalid_argument);
    EXPECT_THROW(leakd::ctl::parse_broker("host:x", o), std::invalid_argument);
    EXPECT_THROW(leakd::ctl::parse_broker(":1883", o), std::invalid_argument);
}

}  // namespace
