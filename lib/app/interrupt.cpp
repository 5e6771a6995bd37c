#include "app/interrupt.hpp"

#include <atomic>

namespace breccia {
namespace {
// Lock-free, hence usable from a signal handler.
std::atomic<int> g_stop{0};
static_assert(std::atomic<int>::is_always_lock_free);
}  // namespace

void request_stop(int signal) noexcept { g_stop.store(signal, std::memory_order_relaxed); }
int stop_signal() noexcept { return g_stop.load(std::memory_order_relaxed); }
void clear_stop() noexcept { g_stop.store(0, std::memory_order_relaxed); }

}  // namespace breccia
