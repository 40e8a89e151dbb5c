// Shared pieces of the libFuzzer targets: a live-heap tracker (ASan's malloc/free hooks) that
// checks memory stays within a fixed multiple of the input size, and a failure that libFuzzer
// reports as a crash with the input saved. See docs/RELIABILITY.md, "Fuzzing".
#pragma once

#include <sanitizer/allocator_interface.h>

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <cstdlib>

namespace vorotet_fuzz {

/// Stops the run: libFuzzer saves the input as crash-*. `what` says which property failed.
[[noreturn]] inline void fail(const char* what) {
  std::fprintf(stderr, "vorotet fuzz property violated: %s\n", what);
  std::abort();
}

/// Peak live heap bytes between start() and peak(), counted by ASan's allocation hooks (every
/// thread). Blocks freed in the window that were allocated before it count negative, so the
/// peak is relative to the heap at start().
class HeapWatch {
 public:
  static void install() {
    static const bool installed = [] {
      __sanitizer_install_malloc_and_free_hooks(&on_malloc, &on_free);
      return true;
    }();
    (void)installed;
  }
  static void start() {
    live_.store(0, std::memory_order_relaxed);
    peak_.store(0, std::memory_order_relaxed);
    armed_.store(true, std::memory_order_release);
  }
  static long long stop() {
    armed_.store(false, std::memory_order_release);
    return peak_.load(std::memory_order_relaxed);
  }

 private:
  static void on_malloc(const volatile void*, std::size_t size) {
    if (!armed_.load(std::memory_order_acquire)) return;
    const long long now = live_.fetch_add(static_cast<long long>(size), std::memory_order_relaxed) +
                          static_cast<long long>(size);
    long long seen = peak_.load(std::memory_order_relaxed);
    while (now > seen && !peak_.compare_exchange_weak(seen, now, std::memory_order_relaxed)) {
    }
  }
  static void on_free(const volatile void* p) {
    if (!armed_.load(std::memory_order_acquire) || p == nullptr) return;
    const std::size_t size = __sanitizer_get_allocated_size(const_cast<const void*>(p));
    live_.fetch_sub(static_cast<long long>(size), std::memory_order_relaxed);
  }
  static inline std::atomic<bool> armed_{false};
  static inline std::atomic<long long> live_{0};
  static inline std::atomic<long long> peak_{0};
};

/// Fails when `peak` live bytes exceed `multiple` times the input size plus `slack` bytes. With
/// VOROTET_FUZZ_HEAP set in the environment, prints every input's peak (to measure the budget).
inline void check_heap(long long peak, std::size_t input_size, long long multiple,
                       long long slack) {
  static const bool print = std::getenv("VOROTET_FUZZ_HEAP") != nullptr;
  if (print) std::fprintf(stderr, "peak heap %lld bytes for %zu input bytes\n", peak, input_size);
  if (peak > multiple * static_cast<long long>(input_size) + slack) {
    std::fprintf(stderr, "peak heap %lld bytes for %zu input bytes (limit %lld x + %lld)\n", peak,
                 input_size, multiple, slack);
    fail("memory beyond a fixed multiple of the input size");
  }
}

}  // namespace vorotet_fuzz
