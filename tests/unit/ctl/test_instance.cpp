// leakctl --instance NAME: the socket of leakd@NAME.service (docs/fleet.md "Instances").

#include <stdexcept>

#include <gtest/gtest.h>

#include "leakd/ctl/connection.hpp"

namespace {

TEST(LeakctlInstance, AnInstanceNameGivesItsSocket) {
    EXPECT_EQ(leakd::ctl::instance_socket_path("north"), "/run/leakd-north/leakd.sock");
    EXPECT_EQ(leakd::ctl::instance_socket_path("plant_2.main-a"),
              "/run/leakd-plant_2.main-a/leakd.sock");
    for (const char* bad : {"", "a/b", "..", ".hidden", "a b", "x$"})
        EXPECT_THROW((void)leakd::ctl::instance_socket_path(bad), std::invalid_argument) << bad;
}

}  // namespace
