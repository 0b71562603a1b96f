#pragma once
// Test-only fault injection (README "Tests"). A build that builds the test suite compiles it
// in (CMake UMBRA_TEST_HOOKS, on with BUILD_TESTING); there UMBRA_TEST_FAULT=NAME makes one
// failure happen on purpose, so the tests can see what umbra does when a device misbehaves.
// Any other build compiles every check to `false`.
#include <cstdlib>
#include <cstring>

namespace umbra {

enum class Fault {
    DeviceLost,          // "device-lost": vkQueueSubmit answers VK_ERROR_DEVICE_LOST
    OutOfDeviceMemory,   // "out-of-device-memory": vkAllocateMemory answers out of memory
    FenceNeverSignals,   // "fence-never-signals": work is never submitted, its fence times out
    SignalWhileWriting,  // "signal-while-writing": SIGTERM arrives half-way through an image
};

#ifdef UMBRA_TEST_HOOKS
inline bool faultInjected(Fault fault) {
    static const char* const chosen = std::getenv("UMBRA_TEST_FAULT");
    static constexpr const char* kNames[] = {"device-lost", "out-of-device-memory",
                                             "fence-never-signals", "signal-while-writing"};
    return chosen != nullptr && std::strcmp(chosen, kNames[static_cast<int>(fault)]) == 0;
}
#else
constexpr bool faultInjected(Fault) {
    return false;
}
#endif

}  // namespace umbra
