#pragma once
// The supervisor thread's event loop: one epoll over fixed descriptors (the listening socket,
// an eventfd of requests), a signalfd, a timerfd (the tick) and any number of tagged
// descriptors (the clients, tags from first_tag on) that all go to one handler. It only
// dispatches; what each event means is its handler's business.

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <sys/signalfd.h>
#include <vector>

namespace leakd::daemon {

class EventLoop {
  public:
    using Handler = std::function<void()>;
    using SignalHandler = std::function<void(const signalfd_siginfo&)>;
    using TaggedHandler = std::function<void(std::uint64_t tag, std::uint32_t events)>;
    /// Tags below are the loop's own (fixed descriptors).
    static constexpr std::uint64_t first_tag = 16;

    /// Throws std::runtime_error when epoll refuses.
    EventLoop();
    ~EventLoop();
    EventLoop(const EventLoop&) = delete;
    EventLoop& operator=(const EventLoop&) = delete;

    /// `on_readable` runs whenever `fd` is readable (the loop does not own `fd`).
    void watch(int fd, Handler on_readable);
    /// Blocks `signals` in this thread and delivers them through a signalfd, one call each.
    void watch_signals(std::initializer_list<int> signals, SignalHandler on_signal);
    /// `on_tick` every `period_s` of monotonic time (overruns collapse into one call).
    void every(double period_s, Handler on_tick);

    /// Tagged descriptors: `events` is an epoll mask. False when epoll refuses (errno set).
    void on_tagged(TaggedHandler handler) { tagged_ = std::move(handler); }
    bool add(int fd, std::uint64_t tag, std::uint32_t events);
    bool modify(int fd, std::uint64_t tag, std::uint32_t events);
    void remove(int fd);

    /// Dispatches until stop(); the events already returned by epoll after stop() are not
    /// dispatched.
    void run();
    void stop() { stopping_ = true; }
    [[nodiscard]] bool stopping() const { return stopping_; }

  private:
    std::uint64_t fixed(int fd, Handler h);

    int epoll_fd_ = -1;
    std::vector<int> owned_;      ///< the signalfd and the timerfd
    std::vector<Handler> fixed_;  ///< by tag - 1
    TaggedHandler tagged_;
    bool stopping_ = false;
};

}  // namespace leakd::daemon
