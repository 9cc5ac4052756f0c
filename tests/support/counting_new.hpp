#pragma once
// The global operator new and delete replaced by ones that count the allocations made while
// `g_counting` is set: the allocation tests' instrument. Replacement functions cannot be inline,
// so this header goes into exactly one translation unit of a program (its allocation test).
// Binaries that include it need -Wno-mismatched-new-delete: g++ 12 cannot see that the replaced
// operator new pairs with the replaced operator delete.

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
    if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
    if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
    return operator new(n);
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete[](void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
    std::free(p);
}
