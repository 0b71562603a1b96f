#pragma once
// The Vulkan instance, the validation messenger, the chosen device and its compute queue.
// Internal to host/vulkan/.
#include <cstdint>
#include <optional>
#include <string>

#include <vulkan/vulkan_raii.hpp>

#include "vulkan/vulkan_renderer.h"

namespace umbra::vulkan {

// What the debug messenger saw: every warning and error counts (DESIGN.md "Validation").
struct ValidationLog {
    int messages = 0;
    std::string first;
};

// The loader, the instance and, with validation, the debug messenger: what both a Context
// and `umbra devices` (listDevices) need. Not movable: the messenger writes into the log.
class Instance {
public:
    explicit Instance(bool validation);
    Instance(const Instance&) = delete;
    Instance& operator=(const Instance&) = delete;

    // Throws DeviceError with the first validation message, if there was any.
    void checkValidation() const;

    // Member order is construction order; destruction runs the other way.
    ValidationLog validationLog;  // outlives the messenger that writes it
    vk::raii::Context context;
    vk::raii::Instance handle = nullptr;
    vk::raii::DebugUtilsMessengerEXT messenger = nullptr;
    bool debugUtils = false;
};

class Context {
public:
    Context(std::optional<int> deviceIndex, bool validation);

    void checkValidation() const { instance.checkValidation(); }

    // Gives `object` a debug name (when VK_EXT_debug_utils is there).
    template <typename T>
    void name(const T& object, const std::string& text) const {
        if (!instance.debugUtils) return;
        device.setDebugUtilsObjectNameEXT(vk::DebugUtilsObjectNameInfoEXT(
            T::objectType, reinterpret_cast<std::uint64_t>(static_cast<typename T::CType>(*object)),
            text.c_str()));
    }

    // Member order is construction order; destruction runs the other way.
    Instance instance;
    vk::raii::PhysicalDevice physicalDevice = nullptr;
    DeviceInfo info;
    std::uint32_t queueFamily = 0;
    vk::raii::Device device = nullptr;
    vk::raii::Queue queue = nullptr;
};

// A vk::SystemError (Vulkan-Hpp's exceptions) as umbra's DeviceError.
[[noreturn]] void rethrowAsDeviceError(const std::string& what);

}  // namespace umbra::vulkan
