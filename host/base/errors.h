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

// cli.md: every error is one line. A file name, or text from a file, may hold anything.
inline std::string withoutControlCharacters(std::string text) {
    for (char& c : text) {
        const auto byte = static_cast<unsigned char>(c);
        if (byte < 0x20 || byte == 0x7f) c = '?';
    }
    return text;
}

inline constexpr int kExitOk = 0;
inline constexpr int kExitDisagree = 1;
inline constexpr int kExitInput = 2;
inline constexpr int kExitDevice = 3;

}  // namespace umbra
