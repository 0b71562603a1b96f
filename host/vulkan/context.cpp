#include "vulkan/context.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "base/errors.h"

namespace umbra {

bool validationRequestedByEnvironment() {
    const char* value = std::getenv("UMBRA_VALIDATION");
    return value != nullptr && std::strcmp(value, "1") == 0;
}

namespace vulkan {

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL onDebugMessage(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                              VkDebugUtilsMessageTypeFlagsEXT,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data,
                                              void* user) {
    auto* log = static_cast<ValidationLog*>(user);
    if (log->messages++ == 0) log->first = data->pMessage ? data->pMessage : "(no message)";
    return VK_FALSE;
}

bool hasExtension(const std::vector<vk::ExtensionProperties>& extensions, const char* name) {
    return std::any_of(extensions.begin(), extensions.end(), [name](const auto& extension) {
        return std::strcmp(extension.extensionName, name) == 0;
    });
}

// The loader is opened at run time (vk::raii::Context), so a machine without one gets an
// error message rather than a binary that does not start.
vk::raii::Context openLoader() {
    try {
        return vk::raii::Context();
    } catch (const std::exception&) {
        throw DeviceError("no Vulkan loader found (libvulkan.so.1; install libvulkan1)");
    }
}

std::string typeName(vk::PhysicalDeviceType type) {
    switch (type) {
        case vk::PhysicalDeviceType::eDiscreteGpu:
            return "discrete";
        case vk::PhysicalDeviceType::eIntegratedGpu:
            return "integrated";
        case vk::PhysicalDeviceType::eVirtualGpu:
            return "virtual";
        case vk::PhysicalDeviceType::eCpu:
            return "cpu";
        default:
            return "other";
    }
}

std::string versionText(std::uint32_t version) {
    return std::to_string(VK_API_VERSION_MAJOR(version)) + "." +
           std::to_string(VK_API_VERSION_MINOR(version)) + "." +
           std::to_string(VK_API_VERSION_PATCH(version));
}

DeviceInfo describe(const vk::raii::PhysicalDevice& device, int index) {
    const vk::PhysicalDeviceProperties properties = device.getProperties();
    DeviceInfo info;
    info.index = index;
    info.name = properties.deviceName.data();
    info.type = typeName(properties.deviceType);
    info.apiVersion = versionText(properties.apiVersion);
    info.driver = "driver version " + std::to_string(properties.driverVersion);
    if (properties.apiVersion >= VK_API_VERSION_1_2) {
        const auto chain = device.getProperties2<vk::PhysicalDeviceProperties2,
                                                 vk::PhysicalDeviceDriverProperties>();
        const auto& driver = chain.get<vk::PhysicalDeviceDriverProperties>();
        info.driver = std::string(driver.driverName.data()) + " " + driver.driverInfo.data();
    }
    return info;
}

std::optional<std::uint32_t> computeQueueFamily(const vk::raii::PhysicalDevice& device) {
    const auto families = device.getQueueFamilyProperties();
    for (std::uint32_t i = 0; i < families.size(); ++i) {
        if (families[i].queueFlags & vk::QueueFlagBits::eCompute) return i;
    }
    return std::nullopt;
}

bool usable(const vk::raii::PhysicalDevice& device) {
    return device.getProperties().apiVersion >= VK_API_VERSION_1_1 &&
           computeQueueFamily(device).has_value();
}

vk::DebugUtilsMessengerCreateInfoEXT messengerInfo(ValidationLog& log) {
    using Severity = vk::DebugUtilsMessageSeverityFlagBitsEXT;
    using Type = vk::DebugUtilsMessageTypeFlagBitsEXT;
    return vk::DebugUtilsMessengerCreateInfoEXT(
        {}, Severity::eWarning | Severity::eError,
        Type::eGeneral | Type::eValidation | Type::ePerformance, &onDebugMessage, &log);
}

vk::raii::Instance createInstance(const vk::raii::Context& context, bool validation,
                                  bool& debugUtils, ValidationLog& log) {
    const auto extensions = context.enumerateInstanceExtensionProperties();
    std::vector<const char*> enabled;
    vk::InstanceCreateFlags flags;
    // Portability drivers (MoltenVK) are listed only when asked for.
    if (hasExtension(extensions, VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME)) {
        enabled.push_back(VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME);
        flags |= vk::InstanceCreateFlagBits::eEnumeratePortabilityKHR;
    }
    debugUtils = hasExtension(extensions, VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    if (debugUtils) enabled.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);

    std::vector<const char*> layers;
    if (validation) {
        const auto available = context.enumerateInstanceLayerProperties();
        const bool found = std::any_of(available.begin(), available.end(), [](const auto& l) {
            return std::strcmp(l.layerName, kValidationLayer) == 0;
        });
        if (!found) {
            throw DeviceError(std::string("UMBRA_VALIDATION=1 but ") + kValidationLayer +
                              " is not installed (Debian: vulkan-validationlayers)");
        }
        if (!debugUtils) throw DeviceError("UMBRA_VALIDATION=1 needs VK_EXT_debug_utils");
        layers.push_back(kValidationLayer);
    }

    const vk::ApplicationInfo application("umbra", VK_MAKE_API_VERSION(0, 0, 1, 0), "umbra",
                                          VK_MAKE_API_VERSION(0, 0, 1, 0), VK_API_VERSION_1_1);
    // Chained into the instance's creation, so that messages of vkCreateInstance count too.
    const vk::DebugUtilsMessengerCreateInfoEXT chained = messengerInfo(log);
    vk::InstanceCreateInfo createInfo(flags, &application, layers, enabled);
    if (validation) createInfo.pNext = &chained;
    return vk::raii::Instance(context, createInfo);
}

}  // namespace

[[noreturn]] void rethrowAsDeviceError(const std::string& what) {
    try {
        throw;
    } catch (const vk::IncompatibleDriverError&) {
        throw DeviceError(what + ": no Vulkan driver found (VK_ERROR_INCOMPATIBLE_DRIVER)");
    } catch (const vk::DeviceLostError&) {
        throw DeviceError(what + ": the device was lost (VK_ERROR_DEVICE_LOST)");
    } catch (const vk::OutOfDeviceMemoryError&) {
        throw DeviceError(what + ": out of device memory");
    } catch (const vk::OutOfHostMemoryError&) {
        throw DeviceError(what + ": out of host memory");
    } catch (const vk::SystemError& error) {
        throw DeviceError(what + ": " + error.what());
    }
}

Instance::Instance(bool validation) : context(openLoader()) {
    try {
        handle = createInstance(context, validation, debugUtils, validationLog);
        if (validation) {
            messenger = vk::raii::DebugUtilsMessengerEXT(handle, messengerInfo(validationLog));
        }
    } catch (const vk::SystemError&) {
        rethrowAsDeviceError("Vulkan initialisation failed");
    }
}

void Instance::checkValidation() const {
    if (validationLog.messages > 0) {
        throw DeviceError("validation: " + std::to_string(validationLog.messages) +
                          " message(s); the first: " + validationLog.first);
    }
}

Context::Context(std::optional<int> deviceIndex, bool validation) : instance(validation) {
    try {
        vk::raii::PhysicalDevices devices(instance.handle);
        if (devices.empty()) throw DeviceError("no Vulkan device found");

        int chosen = -1;
        if (deviceIndex) {
            if (*deviceIndex < 0 || *deviceIndex >= static_cast<int>(devices.size())) {
                throw InputError("--device " + std::to_string(*deviceIndex) + ": there are " +
                                 std::to_string(devices.size()) + " devices (see umbra devices)");
            }
            if (!usable(devices[*deviceIndex])) {
                throw DeviceError("device " + std::to_string(*deviceIndex) +
                                  " has no compute queue or no Vulkan 1.1");
            }
            chosen = *deviceIndex;
        } else {
            // cli.md: the first discrete GPU, else the first integrated one, else any other.
            for (vk::PhysicalDeviceType wanted :
                 {vk::PhysicalDeviceType::eDiscreteGpu, vk::PhysicalDeviceType::eIntegratedGpu}) {
                for (int i = 0; chosen < 0 && i < static_cast<int>(devices.size()); ++i) {
                    if (devices[i].getProperties().deviceType == wanted && usable(devices[i])) {
                        chosen = i;
                    }
                }
            }
            for (int i = 0; chosen < 0 && i < static_cast<int>(devices.size()); ++i) {
                if (usable(devices[i])) chosen = i;
            }
            if (chosen < 0) throw DeviceError("no Vulkan 1.1 device with a compute queue");
        }

        physicalDevice = std::move(devices[chosen]);
        info = describe(physicalDevice, chosen);
        queueFamily = *computeQueueFamily(physicalDevice);
        const float priority = 1.0f;
        const vk::DeviceQueueCreateInfo queueInfo({}, queueFamily, 1, &priority);
        device = vk::raii::Device(physicalDevice, vk::DeviceCreateInfo({}, queueInfo));
        queue = vk::raii::Queue(device, queueFamily, 0);
        name(queue, "umbra compute queue");
    } catch (const vk::SystemError&) {
        rethrowAsDeviceError("Vulkan initialisation failed");
    }
    checkValidation();
}

}  // namespace vulkan

std::vector<DeviceInfo> listDevices(bool validation) {
    const vulkan::Instance instance(validation);
    std::vector<DeviceInfo> list;
    try {
        vk::raii::PhysicalDevices devices(instance.handle);
        for (std::size_t i = 0; i < devices.size(); ++i) {
            list.push_back(vulkan::describe(devices[i], static_cast<int>(i)));
        }
    } catch (const vk::SystemError&) {
        vulkan::rethrowAsDeviceError("listing the Vulkan devices failed");
    }
    instance.checkValidation();
    return list;
}

}  // namespace umbra
