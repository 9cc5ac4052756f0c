#pragma once
// The two processes of the comedi-vm test run in lockstep over a pair of pipes: the plant
// writes its sensor signals to the AO channels that loop back to leakd's AI channels and says
// "sample k is on the wires"; leakd reads, steps, writes its valve outputs and says "done";
// the plant reads the valve outputs back through the AO → AI loopback and advances.
// Messages are fixed-size structs: both ends are the same binary build.

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <unistd.h>

namespace leakd::comedi_vm {

enum class Kind : std::uint32_t { sample = 1, done = 2, stop = 3, truth = 4, failed = 5 };

/// plant → leakd
struct ToLeakd {
    Kind kind = Kind::sample;
    std::uint64_t k = 0;
    double t_s = 0.0;
    /// Kind::sample: the loop voltages the plant put on the wires (the reference the kernel's
    /// path is compared with).
    double volts[4] = {0.0, 0.0, 0.0, 0.0};
    // Kind::truth: the leak as the plant produced it.
    double leak_start_s = -1.0;       ///< when the valve began to open (−1: never)
    double leak_position_m = -1.0;    ///< the node it is at
    double leak_flow_m3s = 0.0;       ///< its flow at the end
    double valve_percent_seen = 0.0;  ///< the largest opening the plant read back (%)
    double mean_friction = 0.0;
    double wall_s = 0.0;
};

/// leakd → plant
struct ToPlant {
    Kind kind = Kind::done;
    std::uint64_t k = 0;
};

template <class T>
bool send(int fd, const T& msg) {
    const auto* p = reinterpret_cast<const char*>(&msg);
    std::size_t left = sizeof(T);
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    return true;
}

template <class T>
bool receive(int fd, T& msg) {
    auto* p = reinterpret_cast<char*>(&msg);
    std::size_t left = sizeof(T);
    while (left > 0) {
        const ssize_t n = ::read(fd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    return true;
}

}  // namespace leakd::comedi_vm
