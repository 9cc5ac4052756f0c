// The per-channel DAQ locks (docs/fleet.md "Instances"): a second holder of a channel is
// refused with a message naming the channel and the first holder; distinct channels coexist;
// a lock is released with its holder, also when the holder is killed.

#include <filesystem>
#include <signal.h>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd/daemon/daq_channel_lock.hpp"

using leakd::daemon::DaqChannelLock;
using leakd::daemon::lock_file_name;
using testing::HasSubstr;

namespace {

struct Dir {
    std::string path;
    Dir() {
        char t[] = "/tmp/leakd-locks-XXXXXX";
        path = ::mkdtemp(t);
    }
    ~Dir() { std::filesystem::remove_all(path); }
};

std::string refusal(const std::string& dir, const std::vector<std::string>& claims) {
    try {
        DaqChannelLock l(dir, claims, "pid 2, config /etc/leakd/south.yaml");
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

TEST(DaqChannelLock, ASharedChannelIsRefusedNamingItsHolder) {
    Dir d;
    const DaqChannelLock first(d.path,
                               {"/dev/comedi0 AI 0", "/dev/comedi0 AI 1", "/dev/comedi0 AO 0"},
                               "pid 1, config /etc/leakd/north.yaml");
    EXPECT_EQ(first.held(), 3u);
    const std::string e = refusal(d.path, {"/dev/comedi0 AI 4", "/dev/comedi0 AI 1"});
    EXPECT_THAT(e, HasSubstr("the DAQ channel /dev/comedi0 AI 1 is in use by another leakd"));
    EXPECT_THAT(e, HasSubstr("pid 1, config /etc/leakd/north.yaml"));
    EXPECT_THAT(e, HasSubstr("two instances cannot share a channel"));
    // The refused one took nothing: AI 4 is still free.
    EXPECT_EQ(DaqChannelLock(d.path, {"/dev/comedi0 AI 4"}, "pid 3").held(), 1u);
}

TEST(DaqChannelLock, DistinctChannelsAndBoardsCoexist) {
    Dir d;
    const DaqChannelLock a(d.path, {"/dev/comedi0 AI 0", "/dev/comedi0 AO 0"}, "pid 1");
    const DaqChannelLock b(d.path, {"/dev/comedi0 AI 2", "/dev/comedi0 AO 1"}, "pid 2");
    const DaqChannelLock c(d.path, {"/dev/comedi1 AI 0", "/dev/comedi1 AO 0"}, "pid 3");
    EXPECT_EQ(a.held() + b.held() + c.held(), 6u);
    // AI 0 and AO 0 of one board are different channels.
    EXPECT_NE(lock_file_name("/dev/comedi0 AI 0"), lock_file_name("/dev/comedi0 AO 0"));
    EXPECT_EQ(lock_file_name("/dev/comedi0 AI 2"), "dev_comedi0_AI_2.lock");
}

TEST(DaqChannelLock, ADriverWithoutHardwareTakesNothing) {
    const DaqChannelLock none("/nonexistent/never/created", {}, "pid 1");
    EXPECT_EQ(none.held(), 0u);
    EXPECT_FALSE(std::filesystem::exists("/nonexistent/never/created"));
}

TEST(DaqChannelLock, TheLockGoesWithItsHolderEvenKilled) {
    Dir d;
    { const DaqChannelLock a(d.path, {"/dev/comedi0 AI 0"}, "pid 1"); }
    EXPECT_EQ(refusal(d.path, {"/dev/comedi0 AI 0"}), "");
    int ready[2];
    ASSERT_EQ(::pipe(ready), 0);
    const pid_t child = ::fork();
    if (child == 0) {
        const DaqChannelLock held(d.path, {"/dev/comedi0 AI 0"}, "pid child");
        (void)!::write(ready[1], "x", 1);
        ::pause();
        std::_Exit(0);
    }
    char c = 0;
    ASSERT_EQ(::read(ready[0], &c, 1), 1);
    EXPECT_THAT(refusal(d.path, {"/dev/comedi0 AI 0"}), HasSubstr("pid child"));
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
    EXPECT_EQ(refusal(d.path, {"/dev/comedi0 AI 0"}), "") << "SIGKILL released it";
    ::close(ready[0]);
    ::close(ready[1]);
}

TEST(DaqChannelLock, AnUnusableDirectoryIsNamed) {
    Dir d;
    const std::string file = d.path + "/file";
    std::FILE* f = std::fopen(file.c_str(), "w");
    std::fclose(f);
    EXPECT_THAT(refusal(file, {"/dev/comedi0 AI 0"}), HasSubstr("daemon.lock_dir"));
}

}  // namespace
