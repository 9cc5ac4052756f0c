// The supervisor's event loop: fixed descriptors, the tick and tagged descriptors are each
// dispatched to their handler, and stop() ends run().

#include <cstdint>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "leakd/daemon/event_loop.hpp"

namespace {

using leakd::daemon::EventLoop;

struct EventFd {
    int fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    ~EventFd() { ::close(fd); }
    void signal() const {
        const std::uint64_t one = 1;
        ASSERT_EQ(::write(fd, &one, sizeof one), static_cast<ssize_t>(sizeof one));
    }
    void drain() const {
        std::uint64_t v = 0;
        (void)::read(fd, &v, sizeof v);
    }
};

TEST(EventLoop, TicksUntilStopped) {
    EventLoop loop;
    int ticks = 0;
    loop.every(0.001, [&] {
        if (++ticks == 3) loop.stop();
    });
    loop.run();
    EXPECT_EQ(ticks, 3);
    EXPECT_TRUE(loop.stopping());
}

TEST(EventLoop, FixedAndTaggedDescriptorsReachTheirHandlers) {
    EventLoop loop;
    EventFd fixed, tagged;
    int fixed_calls = 0;
    std::vector<std::uint64_t> tags;
    loop.watch(fixed.fd, [&] {
        fixed.drain();
        ++fixed_calls;
        tagged.signal();
    });
    loop.on_tagged([&](std::uint64_t tag, std::uint32_t events) {
        EXPECT_TRUE(events & EPOLLIN);
        tagged.drain();
        tags.push_back(tag);
        loop.stop();
    });
    ASSERT_TRUE(loop.add(tagged.fd, EventLoop::first_tag + 1, EPOLLIN));
    fixed.signal();
    loop.run();
    EXPECT_EQ(fixed_calls, 1);
    EXPECT_EQ(tags, std::vector<std::uint64_t>{EventLoop::first_tag + 1});

    // Removed, it is not dispatched any more; modify() on it then fails.
    loop.remove(tagged.fd);
    EXPECT_FALSE(loop.modify(tagged.fd, EventLoop::first_tag + 1, EPOLLIN));
}

}  // namespace
