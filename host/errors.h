#pragma once
// DESIGN.md "Errors": one exception type per exit code of cli.md; main() maps them.
#include <stdexcept>
#include <string>

namespace umbra {

// Bad usage or bad input: unreadable or invalid scene, bad value, bad flag. Exit 2.
struct InputError : std::runtime_error {
    explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// No usable Vulkan device, or a Vulkan failure. Exit 3.
struct DeviceError : std::runtime_error {
    explicit DeviceError(const std::string& message) : std::runtime_error(message) {}
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitDisagree = 1;
inline constexpr int kExitInput = 2;
inline constexpr int kExitDevice = 3;

}  // namespace umbra
