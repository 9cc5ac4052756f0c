#include "leakd/daemon/rt_thread.hpp"

#include <alloca.h>
#include <cerrno>
#include <cstring>
#include <future>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <system_error>

namespace leakd::daemon {

bool lock_all_memory(std::string& error) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return true;
    error = std::string("mlockall failed: ") + std::system_category().message(errno) +
            " (needs CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK, e.g. LimitMEMLOCK=infinity)";
    return false;
}

void prefault_stack(std::size_t bytes) noexcept {
    if (bytes == 0) return;
    // Touching every page makes the kernel map it now, not on the first deep call in a cycle.
    auto* p = static_cast<volatile char*>(alloca(bytes));
    for (std::size_t i = 0; i < bytes; i += 4096)
        p[i] = 0;
    p[bytes - 1] = 0;
}

namespace {

RtSetup set_up_this_thread(const common::RtConfig& c, bool realtime) {
    RtSetup s;
    s.cpus = c.cpus;
    if (!c.cpus.empty()) {
        cpu_set_t set;
        CPU_ZERO(&set);
        for (int cpu : c.cpus)
            CPU_SET(cpu, &set);
        const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
        if (rc == 0)
            s.affinity = true;
        else
            s.problems.push_back(std::string("CPU affinity not set: ") +
                                 std::system_category().message(rc));
    }
    if (!realtime) return s;

    if (c.lock_memory) {
        std::string error;
        s.memory_locked = lock_all_memory(error);
        if (!s.memory_locked) s.problems.push_back(error);
    }
    sched_param p{};
    p.sched_priority = c.priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    if (rc == 0) {
        s.fifo = true;
        s.priority = c.priority;
    } else {
        s.problems.push_back(std::string("SCHED_FIFO priority ") + std::to_string(c.priority) +
                             " refused: " + std::system_category().message(rc) +
                             " (needs CAP_SYS_NICE or RLIMIT_RTPRIO, e.g. LimitRTPRIO=99)");
    }
    prefault_stack(static_cast<std::size_t>(c.stack_prefault_bytes));
    if (c.required && (!s.fifo || (c.lock_memory && !s.memory_locked))) s.refused = true;
    return s;
}

}  // namespace

RtThread::RtThread(RtLoop& loop, const common::RtConfig& config, bool realtime) : loop_(loop) {
    std::promise<RtSetup> ready;
    auto got = ready.get_future();
    // The promise moves into the thread: it must outlive set_value(), not this constructor.
    thread_ = std::thread([this, ready = std::move(ready), config, realtime]() mutable {
        pthread_setname_np(pthread_self(), "leakd-rt");
        RtSetup s = set_up_this_thread(config, realtime);
        const bool refused = s.refused;
        ready.set_value(std::move(s));
        if (!refused) loop_.run();
    });
    setup_ = got.get();
    if (setup_.refused) join();
}

RtThread::~RtThread() {
    join();
}

void RtThread::join() {
    if (!thread_.joinable()) return;
    // The supervisor stops and drains the loop first; here nobody drains any more.
    loop_.abandon();
    thread_.join();
}

}  // namespace leakd::daemon
