#pragma once
// The VkPipelineCache of one device, kept on disk (README "Start-up cache"): for drivers
// that compile the pipeline themselves, the second render of a scene skips that too.
// Internal to host/vulkan/.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

#include "cache/disk_cache.h"

namespace umbra::vulkan {

// Whether `data` starts with a VkPipelineCacheHeaderVersionOne of the device that
// `properties` describe: its size, version one, vendorID, deviceID and pipelineCacheUUID.
// What a driver is given back must pass this; the Vulkan spec lets a driver trust it.
bool isPipelineCacheOf(std::span<const std::byte> data,
                       const vk::PhysicalDeviceProperties& properties);

class PipelineCache {
public:
    PipelineCache() = default;  // none: object() is a null handle
    // Without a cache folder, none. Otherwise created from the entry this device saved, if
    // there is one and its header is this device's, else empty.
    PipelineCache(const vk::raii::Device& device, const vk::PhysicalDeviceProperties& properties,
                  std::optional<DiskCache> cache);

    // What vkCreateComputePipelines is given (a null handle when there is none).
    const vk::raii::PipelineCache& object() const { return object_; }
    // Stores the driver's data if it changed since it was loaded or last saved. Never
    // throws: a cache that cannot be written is not used.
    void save();

private:
    std::optional<DiskCache> cache_;
    vk::PhysicalDeviceProperties properties_;
    std::string key_;
    std::string name_;
    std::vector<std::byte> saved_;  // what the entry holds now, as far as this process knows
    vk::raii::PipelineCache object_ = nullptr;
};

}  // namespace umbra::vulkan
