// A stop request (SIGINT, SIGTERM) that long loops poll between steps, so that
// each running test stops at a step boundary and leaves a checkpoint to resume.
#pragma once

namespace breccia {

/// Async-signal-safe: a signal handler may call it. `signal` > 0.
void request_stop(int signal) noexcept;
/// The signal of the stop request, 0 when there is none.
int stop_signal() noexcept;
/// Forgets the request (tests; a CLI that handled it).
void clear_stop() noexcept;

}  // namespace breccia
