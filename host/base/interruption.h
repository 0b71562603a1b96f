#pragma once
// cli.md: SIGINT or SIGTERM stops the work, removes any temporary file and ends umbra by that
// signal. The handler (cli/main.cpp) only records the signal: the work looks at it where it
// can stop cleanly (between tiles and rows, before an output file is renamed into place) and
// unwinds by throwing Interrupted, so each temporary file is removed by its owner on the way
// out; main() then ends the process by the same signal.
#include <atomic>
#include <csignal>
#include <stdexcept>
#include <string>

namespace umbra {

struct Interrupted : std::runtime_error {
    explicit Interrupted(int signal)
        : std::runtime_error(signal == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM"),
          signal(signal) {}
    int signal;
};

namespace interruption {

// A signal handler may only touch lock-free atomics.
static_assert(std::atomic<int>::is_always_lock_free);
static_assert(std::atomic<const char*>::is_always_lock_free);

// The signal received, 0 while none has been.
inline std::atomic<int> received{0};

// The temporary image being written, if any: a second signal ends umbra at once, and the
// handler removes this file first (unlink is async-signal-safe, a destructor is not).
inline std::atomic<const char*> temporaryFile{nullptr};

}  // namespace interruption

inline bool interruptRequested() {
    return interruption::received.load(std::memory_order_relaxed) != 0;
}

inline void throwIfInterrupted() {
    if (const int signal = interruption::received.load(std::memory_order_relaxed); signal != 0)
        throw Interrupted(signal);
}

}  // namespace umbra
