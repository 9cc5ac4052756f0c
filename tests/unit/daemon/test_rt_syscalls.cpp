// The real-time loop makes no system call but the sleep, the clock read and the DAQ's own:
// proved with a seccomp filter. A forked child warms the loop up, then installs a filter that
// allows only clock_nanosleep, clock_gettime (its vDSO fallback) and exit; any other system
// call traps (SIGSYS) and the handler reports its number to the parent through shared memory.
// Why seccomp and not strace or an LD_PRELOAD shim: the filter sees every system call, also
// those made without libc's wrappers, is exact about which thread and which span of code it
// covers, needs no ptrace permission and no tool on the machine, and fails where it happens.
// The fake DAQ and SimDaq (the simulated plant) do no I/O of their own, so the filter allows
// nothing for them; ComediDaq's read/write add one ioctl (COMEDI_INSNLIST) each.

#include <functional>
#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <memory>
#include <signal.h>
#include <stddef.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "fake_daq.hpp"
#include "leakd/config/config.hpp"
#include "leakd/daemon/rt_loop.hpp"
#include "leakd/hal/sim_daq.hpp"
#include "leakd/scenario/scenario.hpp"

namespace {

using namespace leakd;

struct Shared {
    volatile long trapped_nr;  ///< the forbidden system call, or -1
    volatile long cycles;      ///< cycles run under the filter
};
Shared* g_shared = nullptr;

extern "C" void on_sigsys(int, siginfo_t* info, void*) {
    g_shared->trapped_nr = info->si_syscall;
    syscall(SYS_exit_group, 3);
}

bool install_filter(const std::vector<long>& allowed) {
    std::vector<sock_filter> f;
    f.push_back(BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, arch)));
    f.push_back(BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, AUDIT_ARCH_X86_64, 1, 0));
    f.push_back(BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_KILL_PROCESS));
    f.push_back(BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr)));
    for (long nr : allowed) {
        f.push_back(BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, static_cast<unsigned>(nr), 0, 1));
        f.push_back(BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW));
    }
    f.push_back(BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_TRAP));
    sock_fprog prog{static_cast<unsigned short>(f.size()), f.data()};
    if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) return false;
    return prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &prog) == 0;
}

/// Runs `cycles` cycles of `loop` (real clock) under the filter in a child; returns the
/// trapped system call number, or -1, and the child's status.
std::pair<long, int> run_filtered(daemon::RtLoop& loop, int cycles) {
    g_shared = static_cast<Shared*>(
        mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
    g_shared->trapped_nr = -1;
    g_shared->cycles = 0;
    const pid_t pid = fork();
    if (pid == 0) {
        loop.begin();
        daemon::Snapshot s;
        for (int i = 0; i < 20; ++i) {  // warm-up, unfiltered: lazy binding, first touches
            (void)loop.cycle();
            while (loop.pop_snapshot(s)) {
            }
        }
        struct sigaction sa {};
        sa.sa_sigaction = on_sigsys;
        sa.sa_flags = SA_SIGINFO;
        sigaction(SIGSYS, &sa, nullptr);
        if (!install_filter({SYS_clock_nanosleep, SYS_clock_gettime, SYS_exit_group, SYS_exit,
                             SYS_restart_syscall}))
            syscall(SYS_exit_group, 4);
        for (int i = 0; i < cycles; ++i) {
            (void)loop.cycle();
            while (loop.pop_snapshot(s)) {
            }
            g_shared->cycles = i + 1;
        }
        syscall(SYS_exit_group, 0);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    const long nr = g_shared->trapped_nr;
    const long ran = g_shared->cycles;
    munmap(g_shared, sizeof(Shared));
    EXPECT_EQ(ran, nr < 0 ? cycles : ran);
    return {nr, status};
}

daemon::RtLoopOptions real_clock() {
    daemon::RtLoopOptions o;
    o.time_scale = 50.0;  // 2.4 ms: the sleep is a real clock_nanosleep every cycle
    o.ring_capacity = 64;
    return o;
}

TEST(RtLoopSyscalls, ACycleOnTheFakeDaqCallsOnlyTheSleepAndTheClock) {
    auto cfg = common::load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml");
    cfg.engine.startup_s = 0.5;
    test::FakeDaq daq(cfg);
    daemon::RtLoop loop(cfg, daq, real_clock());
    daemon::RtCommand open;
    open.kind = daemon::RtCommandKind::valve;
    open.open_percent = 100.0;
    open.duration_cycles = 50;
    ASSERT_TRUE(loop.post(open));  // applied (or refused) under the filter
    const auto [nr, status] = run_filtered(loop, 200);
    EXPECT_EQ(nr, -1) << "the loop made system call " << nr << " (see <asm/unistd_64.h>)";
    ASSERT_TRUE(WIFEXITED(status)) << "child status " << status;
    EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(RtLoopSyscalls, ACycleOnSimDaqCallsOnlyTheSleepAndTheClock) {
    auto cfg = common::load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype-sim.yaml");
    auto scenario = common::load_scenario(
        std::string(LEAKD_SOURCE_DIR) + "/config/scenarios/operator-valve-test.yaml", cfg);
    hal::SimDaq daq(cfg.daq, cfg.plant ? *cfg.plant : common::configured_plant(cfg), scenario,
                    cfg.engine.sample_period_s);
    daq.configure();
    daemon::RtLoop loop(cfg, daq, real_clock());
    daq.activate(loop.outputs().safe());
    const auto [nr, status] = run_filtered(loop, 200);
    EXPECT_EQ(nr, -1) << "the loop made system call " << nr << " (see <asm/unistd_64.h>)";
    ASSERT_TRUE(WIFEXITED(status)) << "child status " << status;
    EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(RtLoopSyscallsSelfCheck, TheFilterCatchesASystemCall) {
#if defined(__SANITIZE_THREAD__)
    // ThreadSanitizer wraps signal handlers: its runtime handles the SIGSYS with system calls
    // of its own, which the filter kills, before the test's handler runs. The loop's own
    // cycles are checked under the filter above in this build too; this check of the
    // machinery runs in the release and ASan builds.
    GTEST_SKIP() << "SIGSYS handling under ThreadSanitizer";
#endif
    // The same machinery must fail when the loop does make a call: here, a DAQ doing I/O.
    auto cfg = common::load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml");
    test::FakeDaq daq(cfg);
    daq.syscall_in_read = true;
    daemon::RtLoop loop(cfg, daq, real_clock());
    const auto [nr, status] = run_filtered(loop, 5);
    EXPECT_EQ(nr, SYS_getppid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 3);
}

}  // namespace
