#include "vulkan/pipeline_cache.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace umbra::vulkan {

namespace {

// VkPipelineCacheHeaderVersionOne: headerSize, headerVersion, vendorID, deviceID (4 bytes
// each) and the 16-byte pipelineCacheUUID; 32 bytes.
constexpr std::size_t kHeaderBytes = 16 + VK_UUID_SIZE;

std::uint32_t wordAt(std::span<const std::byte> data, std::size_t offset) {
    std::uint32_t word = 0;
    std::memcpy(&word, data.data() + offset, sizeof(word));
    return word;
}

// The device the entry belongs to, in full; the driver's version too, since a driver
// update may change what its data means even where its UUID forgets to.
std::string keyOf(const vk::PhysicalDeviceProperties& properties) {
    std::string key = "umbra VkPipelineCache\nvendor " + std::to_string(properties.vendorID) +
                      "\ndevice " + std::to_string(properties.deviceID) + "\ndriver " +
                      std::to_string(properties.driverVersion) + "\nuuid ";
    for (const std::uint8_t byte : properties.pipelineCacheUUID) key += std::to_string(byte) + ".";
    return key + "\n";
}

std::vector<std::byte> bytesOf(const std::vector<std::uint8_t>& data) {
    std::vector<std::byte> bytes(data.size());
    std::memcpy(bytes.data(), data.data(), data.size());
    return bytes;
}

}  // namespace

bool isPipelineCacheOf(std::span<const std::byte> data,
                       const vk::PhysicalDeviceProperties& properties) {
    if (data.size() < kHeaderBytes) return false;
    const std::uint32_t headerSize = wordAt(data, 0);
    return headerSize >= kHeaderBytes && headerSize <= data.size() &&
           wordAt(data, 4) == VK_PIPELINE_CACHE_HEADER_VERSION_ONE &&
           wordAt(data, 8) == properties.vendorID && wordAt(data, 12) == properties.deviceID &&
           std::memcmp(data.data() + 16, properties.pipelineCacheUUID.data(), VK_UUID_SIZE) == 0;
}

PipelineCache::PipelineCache(const vk::raii::Device& device,
                             const vk::PhysicalDeviceProperties& properties,
                             std::optional<DiskCache> cache)
    : cache_(std::move(cache)), properties_(properties) {
    if (!cache_) return;
    key_ = keyOf(properties);
    name_ = "pipeline-" + hashHex(key_) + ".bin";
    if (auto loaded = cache_->load(name_, key_); loaded && isPipelineCacheOf(*loaded, properties)) {
        saved_ = std::move(*loaded);
    }
    try {
        object_ = vk::raii::PipelineCache(
            device, vk::PipelineCacheCreateInfo({}, saved_.size(), saved_.data()));
    } catch (const vk::SystemError&) {
        // The driver refused the data it once gave: start empty, and let save() replace it.
        saved_.clear();
        try {
            object_ = vk::raii::PipelineCache(device, vk::PipelineCacheCreateInfo());
        } catch (const vk::SystemError&) {
            cache_.reset();  // no pipeline cache at all; the pipelines are built without
        }
    }
}

void PipelineCache::save() {
    if (!cache_ || !*object_) return;
    try {
        std::vector<std::byte> data = bytesOf(object_.getData());
        if (data == saved_ || !isPipelineCacheOf(data, properties_)) return;
        if (cache_->store(name_, key_, data)) saved_ = std::move(data);
    } catch (const vk::SystemError&) {
        // No data this time: the entry stays as it was.
    }
}

}  // namespace umbra::vulkan
