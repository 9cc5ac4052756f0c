// The real-time loop's cycle allocates nothing: counted with a replaced global operator new
// and, outside the sanitizer builds (whose allocators own malloc), with malloc itself replaced
// (Eigen allocates with malloc, not new). Every path of the cycle runs while counting: warm-up,
// monitoring, valve commands and their results, the alarm, ack, rearm, failed reads, the safe
// outputs, the parked DAQ and its return, a full ring.

#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "counting_new.hpp"
#include "fake_daq.hpp"
#include "leakd/config/config.hpp"
#include "leakd/daemon/rt_loop.hpp"

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
// glibc's own entry points, under the names it exports for exactly this use.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* __libc_memalign(std::size_t, std::size_t);
extern "C" void* malloc(std::size_t n) {
    if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
    return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t s) {
    if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
    return __libc_calloc(n, s);
}
extern "C" void* realloc(void* p, std::size_t n) {
    if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
    return __libc_realloc(p, n);
}
extern "C" int posix_memalign(void** out, std::size_t align, std::size_t n) {
    if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
    *out = __libc_memalign(align, n);
    return *out ? 0 : ENOMEM;
}
extern "C" void* aligned_alloc(std::size_t align, std::size_t n) {
    if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
    return __libc_memalign(align, n);
}
constexpr bool counts_malloc = true;
#else
constexpr bool counts_malloc = false;
#endif

namespace {

using namespace leakd;

TEST(RtLoopAllocation, NoCycleAllocatesOnAnyPath) {
    auto cfg = common::load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml");
    cfg.engine.startup_s = 5.0;
    cfg.engine.isolation_settle_s = 2.0;
    cfg.engine.isolation_window = 20;
    cfg.engine.threshold_default_leak_fraction = 0.01;  // the fake's meters agree exactly
    test::FakeDaq daq(cfg);
    daemon::RtLoopOptions o;
    o.simulated_clock = true;
    o.ring_capacity = 64;
    daemon::RtLoop loop(cfg, daq, o);  // allocates here, before counting
    loop.begin();

    daemon::Snapshot s;
    daemon::RtResult r;
    bool saw[5] = {};
    std::uint64_t token = 0;
    long cycles = 0;
    auto cycle = [&](int n) {
        for (int i = 0; i < n; ++i, ++cycles) {
            g_counting = true;
            const bool go_on = loop.cycle();
            g_counting = false;
            ASSERT_TRUE(go_on);
            while (loop.pop_snapshot(s))
                saw[static_cast<int>(s.estimate.state)] = true;
            while (loop.pop_result(r)) {
            }
        }
    };
    auto post = [&](daemon::RtCommandKind k, double percent, std::uint64_t dur) {
        daemon::RtCommand c;
        c.token = ++token;
        c.kind = k;
        c.open_percent = percent;
        c.duration_cycles = dur;
        ASSERT_TRUE(loop.post(c));
    };

    post(daemon::RtCommandKind::valve, 100.0, 10);  // refused: STARTING
    cycle(60);                                      // STARTING → MONITORING
    post(daemon::RtCommandKind::valve, 100.0, 30);  // accepted; expires in 30 cycles
    cycle(40);
    post(daemon::RtCommandKind::valve, 100.0, 100000);
    cycle(400);  // LEAK → ISOLATED
    post(daemon::RtCommandKind::ack, 0, 0);
    post(daemon::RtCommandKind::ack, 0, 0);        // refused: acknowledged already
    post(daemon::RtCommandKind::valve, 50.0, 10);  // refused: alarm active
    post(daemon::RtCommandKind::valve, 0.0, 0);    // closing: accepted
    cycle(5);
    daq.open_loop_h_out = true;  // FAULT
    cycle(5);
    daq.open_loop_h_out = false;
    daq.fail_reads = cfg.daq.max_consecutive_failures + 2;  // safe outputs, parked DAQ
    cycle(cfg.daq.max_consecutive_failures + 3);
    ASSERT_TRUE(loop.daq_parked());
    daq.fail_reads = 0;
    ASSERT_TRUE(daq.reopen());
    loop.unpark();
    cycle(5);
    post(daemon::RtCommandKind::rearm, 0, 0);
    cycle(60);
    // A full ring: the simulated clock would wait, so the real clock's drop path runs here.
    daemon::RtLoopOptions real;
    real.ring_capacity = 4;
    real.time_scale = 1000.0;
    daemon::RtLoop fast(cfg, daq, real);
    fast.begin();
    g_counting = true;
    for (int i = 0; i < 10; ++i)
        (void)fast.cycle();
    g_counting = false;

    EXPECT_EQ(g_allocations.load(), 0) << "a cycle allocated (" << cycles << " cycles)";
    for (int st = 0; st < 5; ++st)
        EXPECT_TRUE(saw[st]) << "state " << st << " not exercised";
    if (!counts_malloc) GTEST_LOG_(INFO) << "sanitizer build: malloc itself not counted";
}

TEST(RtLoopAllocationSelfCheck, TheCounterSeesAllocations) {
    g_allocations = 0;
    g_counting = true;
    auto* v = new std::vector<int>(10);
    void* m = std::malloc(32);
    g_counting = false;
    delete v;
    std::free(m);
    EXPECT_GE(g_allocations.load(), counts_malloc ? 2 : 1);
}

}  // namespace
