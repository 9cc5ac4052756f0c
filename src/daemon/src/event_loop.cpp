#include "leakd/daemon/event_loop.hpp"

#include <cerrno>
#include <signal.h>
#include <stdexcept>
#include <string>
#include <sys/epoll.h>
#include <sys/timerfd.h>
#include <system_error>
#include <unistd.h>

#include <spdlog/spdlog.h>

namespace leakd::daemon {
namespace {

[[noreturn]] void fail(const char* what) {
    throw std::runtime_error(std::string(what) + ": " + std::system_category().message(errno));
}

}  // namespace

EventLoop::EventLoop() {
    epoll_fd_ = epoll_create1(EPOLL_CLOEXEC);
    if (epoll_fd_ < 0) fail("epoll_create1");
}

EventLoop::~EventLoop() {
    for (int fd : owned_)
        ::close(fd);
    if (epoll_fd_ >= 0) ::close(epoll_fd_);
}

std::uint64_t EventLoop::fixed(int fd, Handler h) {
    fixed_.push_back(std::move(h));
    const auto tag = static_cast<std::uint64_t>(fixed_.size());
    if (tag >= first_tag) throw std::logic_error("EventLoop: too many fixed descriptors");
    if (!add(fd, tag, EPOLLIN)) fail("epoll_ctl");
    return tag;
}

void EventLoop::watch(int fd, Handler on_readable) {
    fixed(fd, std::move(on_readable));
}

void EventLoop::watch_signals(std::initializer_list<int> signals, SignalHandler on_signal) {
    sigset_t mask;
    sigemptyset(&mask);
    for (int s : signals)
        sigaddset(&mask, s);
    pthread_sigmask(SIG_BLOCK, &mask, nullptr);
    const int fd = signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
    if (fd < 0) fail("signalfd");
    owned_.push_back(fd);
    fixed(fd, [fd, on_signal = std::move(on_signal)] {
        signalfd_siginfo si{};
        while (::read(fd, &si, sizeof si) == sizeof si)
            on_signal(si);
    });
}

void EventLoop::every(double period_s, Handler on_tick) {
    const int fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    if (fd < 0) fail("timerfd_create");
    owned_.push_back(fd);
    const auto ns = static_cast<long>(period_s * 1e9);
    itimerspec its{};
    its.it_interval.tv_sec = ns / 1'000'000'000;
    its.it_interval.tv_nsec = ns % 1'000'000'000;
    its.it_value = its.it_interval;
    timerfd_settime(fd, 0, &its, nullptr);
    fixed(fd, [fd, on_tick = std::move(on_tick)] {
        std::uint64_t expirations = 0;
        (void)::read(fd, &expirations, sizeof expirations);
        on_tick();
    });
}

bool EventLoop::add(int fd, std::uint64_t tag, std::uint32_t events) {
    epoll_event ev{};
    ev.events = events;
    ev.data.u64 = tag;
    return epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev) == 0;
}

bool EventLoop::modify(int fd, std::uint64_t tag, std::uint32_t events) {
    epoll_event ev{};
    ev.events = events;
    ev.data.u64 = tag;
    return epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, fd, &ev) == 0;
}

void EventLoop::remove(int fd) {
    epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, fd, nullptr);
}

void EventLoop::run() {
    std::vector<epoll_event> ready(64);
    while (!stopping_) {
        const int n = epoll_wait(epoll_fd_, ready.data(), static_cast<int>(ready.size()), -1);
        if (n < 0) {
            if (errno == EINTR) continue;
            spdlog::error("epoll_wait: {}", std::system_category().message(errno));
            break;
        }
        for (int i = 0; i < n && !stopping_; ++i) {
            const std::uint64_t tag = ready[static_cast<std::size_t>(i)].data.u64;
            const std::uint32_t ev = ready[static_cast<std::size_t>(i)].events;
            if (tag >= 1 && tag <= fixed_.size())
                fixed_[tag - 1]();
            else if (tag >= first_tag && tagged_)
                tagged_(tag, ev);
        }
    }
}

}  // namespace leakd::daemon
