// Several leakd instances on one PC (issue 16 §1, docs/fleet.md "Instances"): leakctl
// --instance NAME talks to leakd@NAME.service's socket, and says which when it is not there.

#include <string>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd_process.hpp"

namespace {

using leakd::hil::Result;
using leakd::hil::sh;
using testing::HasSubstr;

TEST(LeakctlInstance, NamesTheInstancesSocket) {
    const std::string name = "nosuch-" + std::to_string(::getpid());
    Result r = sh(std::string(LEAKCTL_BIN) + " --instance " + name + " status");
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_THAT(r.out, HasSubstr("/run/leakd-" + name + "/leakd.sock"));
    r = sh(std::string(LEAKCTL_BIN) + " --instance a --socket /tmp/x.sock status");
    EXPECT_EQ(r.code, 2) << r.out;
    r = sh(std::string(LEAKCTL_BIN) + " --instance a/b status");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_THAT(r.out, HasSubstr("is not an instance name"));
}

}  // namespace
