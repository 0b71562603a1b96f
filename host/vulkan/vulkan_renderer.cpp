#include "vulkan/vulkan_renderer.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <span>
#include <type_traits>

#include "errors.h"
#include "vulkan/context.h"

namespace umbra {

namespace {

using vulkan::Context;

// A submission that has not finished by then is taken for a hung device (cli.md exit 3).
constexpr std::uint64_t kFenceTimeoutNs = 60ull * 1000 * 1000 * 1000;
// Pixels per tile side at one sample, rounded to whole workgroups: small enough that no
// submission runs long, large enough that a CPU device (lavapipe) keeps all its threads
// busy. With n x n samples the side is divided by n, so every tile casts about as many rays.
constexpr int kTileSize = 256;
constexpr std::uint32_t kTimestampQueries = 2;

struct Buffer {
    vk::raii::Buffer buffer = nullptr;
    vk::raii::DeviceMemory memory = nullptr;
    vk::DeviceSize size = 0;
    void* mapped = nullptr;  // host-visible buffers stay mapped
};

std::uint32_t memoryType(const Context& context, std::uint32_t allowed,
                         vk::MemoryPropertyFlags required, vk::MemoryPropertyFlags preferred) {
    const auto properties = context.physicalDevice.getMemoryProperties();
    for (vk::MemoryPropertyFlags wanted : {required | preferred, required}) {
        for (std::uint32_t i = 0; i < properties.memoryTypeCount; ++i) {
            if ((allowed & (1u << i)) &&
                (properties.memoryTypes[i].propertyFlags & wanted) == wanted) {
                return i;
            }
        }
    }
    throw DeviceError("the device has no memory type for a buffer");
}

Buffer createBuffer(const Context& context, vk::DeviceSize size, vk::BufferUsageFlags usage,
                    bool hostVisible, const std::string& name) {
    Buffer result;
    result.size = size;
    result.buffer = vk::raii::Buffer(context.device, vk::BufferCreateInfo({}, size, usage));
    const vk::MemoryRequirements requirements = result.buffer.getMemoryRequirements();
    using Memory = vk::MemoryPropertyFlagBits;
    const std::uint32_t type =
        hostVisible ? memoryType(context, requirements.memoryTypeBits,
                                 Memory::eHostVisible | Memory::eHostCoherent, Memory::eHostCached)
                    : memoryType(context, requirements.memoryTypeBits, Memory::eDeviceLocal, {});
    result.memory =
        vk::raii::DeviceMemory(context.device, vk::MemoryAllocateInfo(requirements.size, type));
    result.buffer.bindMemory(*result.memory, 0);
    if (hostVisible) result.mapped = result.memory.mapMemory(0, size);
    context.name(result.buffer, name);
    context.name(result.memory, name + " memory");
    return result;
}

// Everything a command buffer did before (in submission order) is complete and visible
// to what it does next: the passes of one render are few and large, so one global barrier
// per submission costs nothing and leaves no hazard to reason about.
void fullBarrier(const vk::raii::CommandBuffer& commands) {
    using Stage = vk::PipelineStageFlagBits;
    using Access = vk::AccessFlagBits;
    const vk::MemoryBarrier barrier(
        Access::eShaderWrite | Access::eTransferWrite,
        Access::eShaderRead | Access::eShaderWrite | Access::eUniformRead |
            Access::eTransferRead | Access::eTransferWrite | Access::eHostRead);
    commands.pipelineBarrier(Stage::eComputeShader | Stage::eTransfer,
                             Stage::eComputeShader | Stage::eTransfer | Stage::eHost, {},
                             barrier, {}, {});
}

// The read-only arrays of the scene (shaders/layout.h bindings), each a uniform texel
// buffer of 32-bit words rather than a storage buffer: lavapipe (Mesa 22) loads from a
// storage buffer one lane and one component at a time, with a branch for each, where a
// texel fetch is a gather for all lanes at once (README "Benchmarks").
constexpr int kSceneArrayBindings[] = {
    gpu::kBindingSpheres,   gpu::kBindingPlanes,        gpu::kBindingTriangles,
    gpu::kBindingMaterials, gpu::kBindingLights,        gpu::kBindingBvhNodes,
    gpu::kBindingBvhPrimitives, gpu::kBindingTriangleAttributes, gpu::kBindingTextures,
    gpu::kBindingTexels};

// One array of the scene: what it holds, how big its buffer is, and the texel format the
// shader reads it in: four words per texel for arrays of the vec4-slot structs, one for
// arrays of 32-bit values.
struct SceneArray {
    int binding;
    const void* data;
    vk::DeviceSize dataBytes;
    vk::DeviceSize bufferBytes;  // a buffer may not be empty: an empty array gets 16 bytes
    vk::Format format;
    vk::DeviceSize texelBytes;
    const char* name;
};

template <typename T>
SceneArray arrayOf(int binding, const std::vector<T>& items, const char* name) {
    static_assert(sizeof(T) % 16 == 0 || sizeof(T) == 4);
    const bool words = sizeof(T) == 4;
    const vk::DeviceSize bytes = items.size() * sizeof(T);
    return {binding,
            items.data(),
            bytes,
            std::max<vk::DeviceSize>(16, bytes),
            words ? vk::Format::eR32Uint : vk::Format::eR32G32B32A32Uint,
            words ? vk::DeviceSize{4} : vk::DeviceSize{16},
            name};
}

}  // namespace

struct VulkanRenderer::Impl {
    Impl(const GpuOptions& options);

    void checkOptions() const;
    void checkMemory(std::span<const SceneArray> arrays, vk::DeviceSize bandBytes) const;
    void submitAndWait(const std::function<void(const vk::raii::CommandBuffer&)>& record,
                       const char* what);
    double elapsedSeconds() const;  // between the two timestamps of the last submission
    Image render(const PackedScene& scene, const RenderSettings& settings);

    GpuOptions options;
    Context context;
    vk::PhysicalDeviceLimits limits;
    bool timestamps = false;
    vk::raii::DescriptorSetLayout setLayout = nullptr;
    vk::raii::PipelineLayout pipelineLayout = nullptr;
    vk::raii::Pipeline pipeline = nullptr;
    vk::raii::CommandPool commandPool = nullptr;
    vk::raii::QueryPool queryPool = nullptr;
    GpuTimings timings;
    std::uint64_t raysCast = 0;
};

VulkanRenderer::Impl::Impl(const GpuOptions& chosen)
    : options(chosen), context(chosen.device, chosen.validation) {
    limits = context.physicalDevice.getProperties().limits;
    checkOptions();
    const ShaderSources sources =
        options.shaderDir ? ShaderSources(*options.shaderDir) : ShaderSources();
    const std::vector<std::uint32_t> spirv =
        compileComputeShader(sources, "raytrace.comp", options.defines);
    try {
        std::vector<vk::DescriptorSetLayoutBinding> bindings;
        bindings.emplace_back(gpu::kBindingScene, vk::DescriptorType::eUniformBuffer, 1,
                              vk::ShaderStageFlagBits::eCompute);
        for (int binding : kSceneArrayBindings) {
            bindings.emplace_back(binding, vk::DescriptorType::eUniformTexelBuffer, 1,
                                  vk::ShaderStageFlagBits::eCompute);
        }
        for (int binding : {gpu::kBindingImage, gpu::kBindingRayCounter}) {
            bindings.emplace_back(binding, vk::DescriptorType::eStorageBuffer, 1,
                                  vk::ShaderStageFlagBits::eCompute);
        }
        setLayout = vk::raii::DescriptorSetLayout(context.device,
                                                  vk::DescriptorSetLayoutCreateInfo({}, bindings));
        context.name(setLayout, "umbra scene descriptor set layout");

        const vk::PushConstantRange pushRange(vk::ShaderStageFlagBits::eCompute, 0,
                                              sizeof(gpu::TileConstants));
        pipelineLayout = vk::raii::PipelineLayout(
            context.device, vk::PipelineLayoutCreateInfo({}, *setLayout, pushRange));
        context.name(pipelineLayout, "umbra raytrace pipeline layout");

        const vk::raii::ShaderModule module(context.device,
                                            vk::ShaderModuleCreateInfo({}, spirv));
        context.name(module, "raytrace.comp");
        // DESIGN.md: the workgroup size is a specialization constant (ids 0 and 1).
        const std::uint32_t workgroup[2] = {static_cast<std::uint32_t>(options.workgroupWidth),
                                            static_cast<std::uint32_t>(options.workgroupHeight)};
        const vk::SpecializationMapEntry entries[2] = {{0, 0, 4}, {1, 4, 4}};
        const vk::SpecializationInfo specialization(2, entries, sizeof(workgroup), workgroup);
        const vk::PipelineShaderStageCreateInfo stage({}, vk::ShaderStageFlagBits::eCompute,
                                                      *module, "main", &specialization);
        pipeline = vk::raii::Pipeline(context.device, nullptr,
                                      vk::ComputePipelineCreateInfo({}, stage, *pipelineLayout));
        context.name(pipeline, "umbra raytrace pipeline");

        commandPool = vk::raii::CommandPool(
            context.device, vk::CommandPoolCreateInfo(
                                vk::CommandPoolCreateFlagBits::eResetCommandBuffer |
                                    vk::CommandPoolCreateFlagBits::eTransient,
                                context.queueFamily));
        context.name(commandPool, "umbra command pool");

        const auto families = context.physicalDevice.getQueueFamilyProperties();
        timestamps = families[context.queueFamily].timestampValidBits > 0 &&
                     limits.timestampPeriod > 0.0f;
        if (timestamps) {
            queryPool = vk::raii::QueryPool(
                context.device,
                vk::QueryPoolCreateInfo({}, vk::QueryType::eTimestamp, kTimestampQueries));
            context.name(queryPool, "umbra timestamps");
        }
    } catch (const vk::SystemError&) {
        vulkan::rethrowAsDeviceError("creating the raytrace pipeline failed");
    }
    context.checkValidation();
}

void VulkanRenderer::Impl::checkOptions() const {
    // A tile is at most kTileSize pixels square: at most that many workgroups per axis
    // (Vulkan guarantees 65535, so this guards against a broken driver only).
    if (static_cast<std::uint32_t>(kTileSize) > limits.maxComputeWorkGroupCount[0] ||
        static_cast<std::uint32_t>(kTileSize) > limits.maxComputeWorkGroupCount[1]) {
        throw DeviceError(context.info.name + " dispatches fewer than " +
                          std::to_string(kTileSize) + " workgroups per axis");
    }
    const int width = options.workgroupWidth;
    const int height = options.workgroupHeight;
    const std::string flag = "--workgroup " + std::to_string(width) + "x" + std::to_string(height);
    if (width < 1 || height < 1) throw InputError(flag + ": each side must be at least 1");
    if (static_cast<std::uint32_t>(width) > limits.maxComputeWorkGroupSize[0] ||
        static_cast<std::uint32_t>(height) > limits.maxComputeWorkGroupSize[1] ||
        static_cast<std::uint64_t>(width) * height > limits.maxComputeWorkGroupInvocations) {
        throw InputError(flag + ": the device allows at most " +
                         std::to_string(limits.maxComputeWorkGroupSize[0]) + "x" +
                         std::to_string(limits.maxComputeWorkGroupSize[1]) + " and " +
                         std::to_string(limits.maxComputeWorkGroupInvocations) +
                         " invocations per workgroup");
    }
}

// Refuses, with the numbers, a render whose buffers cannot fit the device's memory heaps,
// rather than letting an allocation fail half-way.
void VulkanRenderer::Impl::checkMemory(std::span<const SceneArray> arrays,
                                       vk::DeviceSize bandBytes) const {
    vk::DeviceSize needed = 2 * bandBytes + sizeof(gpu::SceneUniforms) +  // band + read-back
                            2 * sizeof(gpu::RayCounter);
    for (const SceneArray& array : arrays) needed += 2 * array.bufferBytes;  // + staging
    const auto memory = context.physicalDevice.getMemoryProperties();
    vk::DeviceSize largestHeap = 0;
    for (std::uint32_t i = 0; i < memory.memoryHeapCount; ++i) {
        largestHeap = std::max(largestHeap, memory.memoryHeaps[i].size);
    }
    if (needed > largestHeap) {
        throw DeviceError("the scene and image need " + std::to_string(needed >> 20) +
                          " MiB of buffers; " + context.info.name + "'s largest memory heap has " +
                          std::to_string(largestHeap >> 20) + " MiB");
    }
}

void VulkanRenderer::Impl::submitAndWait(
    const std::function<void(const vk::raii::CommandBuffer&)>& record, const char* what) {
    vk::raii::CommandBuffers buffers(
        context.device,
        vk::CommandBufferAllocateInfo(*commandPool, vk::CommandBufferLevel::ePrimary, 1));
    const vk::raii::CommandBuffer& commands = buffers.front();
    context.name(commands, std::string("umbra commands: ") + what);
    commands.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    fullBarrier(commands);
    if (timestamps) {
        commands.resetQueryPool(*queryPool, 0, kTimestampQueries);
        commands.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *queryPool, 0);
    }
    record(commands);
    fullBarrier(commands);
    if (timestamps) {
        commands.writeTimestamp(vk::PipelineStageFlagBits::eBottomOfPipe, *queryPool, 1);
    }
    commands.end();

    const vk::raii::Fence fence(context.device, vk::FenceCreateInfo());
    context.name(fence, std::string("umbra fence: ") + what);
    const vk::CommandBuffer handle = *commands;
    context.queue.submit(vk::SubmitInfo({}, {}, handle), *fence);
    if (context.device.waitForFences(*fence, VK_TRUE, kFenceTimeoutNs) != vk::Result::eSuccess) {
        throw DeviceError(std::string(what) + " did not finish within " +
                          std::to_string(kFenceTimeoutNs / 1000000000ull) + " s (fence time-out)");
    }
}

double VulkanRenderer::Impl::elapsedSeconds() const {
    if (!timestamps) return 0.0;
    const auto [result, ticks] = queryPool.getResults<std::uint64_t>(
        0, kTimestampQueries, kTimestampQueries * sizeof(std::uint64_t), sizeof(std::uint64_t),
        vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
    if (result != vk::Result::eSuccess || ticks[1] < ticks[0]) return 0.0;
    return static_cast<double>(ticks[1] - ticks[0]) * limits.timestampPeriod * 1e-9;
}

Image VulkanRenderer::Impl::render(const PackedScene& scene, const RenderSettings& settings) {
    const int width = scene.width();
    const int height = scene.height();
    Image image(width, height, imageKindOf(settings.aov));
    timings = GpuTimings{};
    raysCast = 0;

    // The arrays of the scene, one for each of kSceneArrayBindings. Each must fit one texel
    // buffer; the image is a storage buffer, split into bands of rows that fit one.
    const SceneArray arrays[] = {
        arrayOf(gpu::kBindingSpheres, scene.spheres, "umbra spheres"),
        arrayOf(gpu::kBindingPlanes, scene.planes, "umbra planes"),
        arrayOf(gpu::kBindingTriangles, scene.triangles, "umbra triangles"),
        arrayOf(gpu::kBindingMaterials, scene.materials, "umbra materials"),
        arrayOf(gpu::kBindingLights, scene.lights, "umbra lights"),
        arrayOf(gpu::kBindingBvhNodes, scene.bvhNodes, "umbra BVH nodes"),
        arrayOf(gpu::kBindingBvhPrimitives, scene.bvhPrimitives, "umbra BVH primitives"),
        arrayOf(gpu::kBindingTriangleAttributes, scene.triangleAttributes,
                "umbra triangle attributes"),
        arrayOf(gpu::kBindingTextures, scene.textures, "umbra textures"),
        arrayOf(gpu::kBindingTexels, scene.texels, "umbra texels"),
    };
    static_assert(std::extent_v<decltype(arrays)> == std::size(kSceneArrayBindings));
    for (const SceneArray& array : arrays) {
        const vk::DeviceSize texels = array.bufferBytes / array.texelBytes;
        if (texels > limits.maxTexelBufferElements) {
            throw DeviceError(std::string(array.name) + " need a texel buffer of " +
                              std::to_string(texels) + " texels of " +
                              std::to_string(array.texelBytes) + " bytes; " +
                              context.info.name + " allows " +
                              std::to_string(limits.maxTexelBufferElements));
        }
    }
    const vk::DeviceSize range = limits.maxStorageBufferRange;
    const vk::DeviceSize rowBytes = static_cast<vk::DeviceSize>(width) * sizeof(glm::vec4);
    const int bandRows = static_cast<int>(std::min<vk::DeviceSize>(height, range / rowBytes));
    const vk::DeviceSize bandBytes = rowBytes * bandRows;
    checkMemory(arrays, bandBytes);

    gpu::SceneUniforms uniforms = scene.uniforms;
    uniforms.options.x = aovConstant(settings.aov);

    try {
        using Usage = vk::BufferUsageFlagBits;
        Buffer uniformBuffer = createBuffer(context, sizeof(uniforms),
                                            Usage::eUniformBuffer | Usage::eTransferDst, false,
                                            "umbra scene uniforms");
        std::vector<Buffer> sceneBuffers;
        std::vector<vk::raii::BufferView> sceneViews;
        for (const SceneArray& array : arrays) {
            sceneBuffers.push_back(createBuffer(context, array.bufferBytes,
                                                Usage::eUniformTexelBuffer | Usage::eTransferDst,
                                                false, array.name));
            sceneViews.emplace_back(context.device,
                                    vk::BufferViewCreateInfo({}, *sceneBuffers.back().buffer,
                                                             array.format, 0, VK_WHOLE_SIZE));
            context.name(sceneViews.back(), std::string(array.name) + " view");
        }
        Buffer band = createBuffer(context, bandBytes, Usage::eStorageBuffer | Usage::eTransferSrc,
                                   false, "umbra image band");
        Buffer readback = createBuffer(context, bandBytes, Usage::eTransferDst, true,
                                       "umbra image read-back");
        // Device-local, so that the shader's atomics stay on the device; copied out at the end.
        Buffer rayCounter = createBuffer(context, sizeof(gpu::RayCounter),
                                         Usage::eStorageBuffer | Usage::eTransferDst |
                                             Usage::eTransferSrc,
                                         false, "umbra ray counter");
        Buffer rayCounterReadback = createBuffer(context, sizeof(gpu::RayCounter),
                                                 Usage::eTransferDst, true,
                                                 "umbra ray counter read-back");

        // --- Upload: one staging buffer, one copy per array ---
        vk::DeviceSize stagingBytes = sizeof(uniforms);
        for (const SceneArray& array : arrays) stagingBytes += array.bufferBytes;
        Buffer staging = createBuffer(context, stagingBytes, Usage::eTransferSrc, true,
                                      "umbra upload staging");
        auto* bytes = static_cast<char*>(staging.mapped);
        std::memset(bytes, 0, stagingBytes);
        std::memcpy(bytes, &uniforms, sizeof(uniforms));
        std::vector<vk::DeviceSize> offsets;
        vk::DeviceSize offset = sizeof(uniforms);
        for (const SceneArray& array : arrays) {
            if (array.dataBytes > 0) std::memcpy(bytes + offset, array.data, array.dataBytes);
            offsets.push_back(offset);
            offset += array.bufferBytes;
        }
        const auto uploadStart = std::chrono::steady_clock::now();
        submitAndWait(
            [&](const vk::raii::CommandBuffer& commands) {
                commands.copyBuffer(*staging.buffer, *uniformBuffer.buffer,
                                    vk::BufferCopy(0, 0, sizeof(uniforms)));
                for (std::size_t i = 0; i < sceneBuffers.size(); ++i) {
                    commands.copyBuffer(*staging.buffer, *sceneBuffers[i].buffer,
                                        vk::BufferCopy(offsets[i], 0, arrays[i].bufferBytes));
                }
                commands.fillBuffer(*rayCounter.buffer, 0, VK_WHOLE_SIZE, 0);
            },
            "the upload");
        timings.upload = std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                       uploadStart)
                             .count();

        // --- Descriptors ---
        const auto texelBuffers = static_cast<std::uint32_t>(std::size(arrays));
        const vk::DescriptorPoolSize poolSizes[] = {
            {vk::DescriptorType::eUniformBuffer, 1},
            {vk::DescriptorType::eUniformTexelBuffer, texelBuffers},
            {vk::DescriptorType::eStorageBuffer, 2}};
        const vk::raii::DescriptorPool descriptorPool(
            context.device,
            vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet,
                                         1, poolSizes));
        context.name(descriptorPool, "umbra descriptor pool");
        vk::raii::DescriptorSets sets(context.device,
                                      vk::DescriptorSetAllocateInfo(*descriptorPool, *setLayout));
        const vk::raii::DescriptorSet& set = sets.front();
        context.name(set, "umbra scene descriptor set");
        const vk::DescriptorBufferInfo uniformInfo(*uniformBuffer.buffer, 0, VK_WHOLE_SIZE);
        const vk::DescriptorBufferInfo bandInfo(*band.buffer, 0, VK_WHOLE_SIZE);
        const vk::DescriptorBufferInfo counterInfo(*rayCounter.buffer, 0, VK_WHOLE_SIZE);
        std::vector<vk::BufferView> viewHandles;
        for (const vk::raii::BufferView& view : sceneViews) viewHandles.push_back(*view);
        std::vector<vk::WriteDescriptorSet> writes;
        writes.emplace_back(*set, gpu::kBindingScene, 0, vk::DescriptorType::eUniformBuffer,
                            nullptr, uniformInfo);
        writes.emplace_back(*set, gpu::kBindingImage, 0, vk::DescriptorType::eStorageBuffer,
                            nullptr, bandInfo);
        writes.emplace_back(*set, gpu::kBindingRayCounter, 0,
                            vk::DescriptorType::eStorageBuffer, nullptr, counterInfo);
        for (std::size_t i = 0; i < viewHandles.size(); ++i) {
            writes.emplace_back(*set, arrays[i].binding, 0,
                                vk::DescriptorType::eUniformTexelBuffer, nullptr, nullptr,
                                viewHandles[i]);
        }
        context.device.updateDescriptorSets(writes, {});

        // --- Tiles, band by band; each band read back before the next ---
        const int tileSide = std::max(1, kTileSize / scene.uniforms.image.z);
        const int tileWidth = std::max(1, tileSide / options.workgroupWidth) * options.workgroupWidth;
        const int tileHeight =
            std::max(1, tileSide / options.workgroupHeight) * options.workgroupHeight;
        const int tilesAcross = (width + tileWidth - 1) / tileWidth;
        const int tilesTotal = tilesAcross * ((height + tileHeight - 1) / tileHeight);
        int tilesDone = 0;
        for (int bandStart = 0; bandStart < height; bandStart += bandRows) {
            const int bandEnd = std::min(height, bandStart + bandRows);
            for (int y = bandStart; y < bandEnd; y += tileHeight) {
                for (int x = 0; x < width; x += tileWidth) {
                    const int w = std::min(tileWidth, width - x);
                    const int h = std::min(tileHeight, bandEnd - y);
                    const gpu::TileConstants tile{glm::ivec4(x, y, bandStart, bandEnd)};
                    submitAndWait(
                        [&](const vk::raii::CommandBuffer& commands) {
                            commands.bindPipeline(vk::PipelineBindPoint::eCompute, *pipeline);
                            commands.bindDescriptorSets(vk::PipelineBindPoint::eCompute,
                                                        *pipelineLayout, 0, *set, {});
                            commands.pushConstants<gpu::TileConstants>(
                                *pipelineLayout, vk::ShaderStageFlagBits::eCompute, 0, tile);
                            commands.dispatch(
                                (w + options.workgroupWidth - 1) / options.workgroupWidth,
                                (h + options.workgroupHeight - 1) / options.workgroupHeight, 1);
                        },
                        "a tile");
                    timings.shader += elapsedSeconds();
                    if (settings.progress) settings.progress(std::min(1.0, double(++tilesDone) / tilesTotal));
                }
            }
            const vk::DeviceSize bytesInBand = rowBytes * (bandEnd - bandStart);
            const auto readStart = std::chrono::steady_clock::now();
            submitAndWait(
                [&](const vk::raii::CommandBuffer& commands) {
                    commands.copyBuffer(*band.buffer, *readback.buffer,
                                        vk::BufferCopy(0, 0, bytesInBand));
                    if (bandEnd == height) {
                        commands.copyBuffer(*rayCounter.buffer, *rayCounterReadback.buffer,
                                            vk::BufferCopy(0, 0, sizeof(gpu::RayCounter)));
                    }
                },
                "the read-back");
            const auto* pixels = static_cast<const glm::vec4*>(readback.mapped);
            for (int y = bandStart; y < bandEnd; ++y) {
                for (int x = 0; x < width; ++x) {
                    image.at(x, y) = glm::vec3(
                        pixels[static_cast<std::size_t>(y - bandStart) * width + x]);
                }
            }
            timings.readback += std::chrono::duration<double>(
                                    std::chrono::steady_clock::now() - readStart)
                                    .count();
        }
        gpu::RayCounter counter;
        std::memcpy(&counter, rayCounterReadback.mapped, sizeof(counter));
        raysCast = (std::uint64_t(counter.rays.y) << 32) | counter.rays.x;
    } catch (const vk::SystemError&) {
        vulkan::rethrowAsDeviceError("rendering on " + context.info.name + " failed");
    }
    context.checkValidation();
    return image;
}

VulkanRenderer::VulkanRenderer(const GpuOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}

VulkanRenderer::~VulkanRenderer() = default;

Image VulkanRenderer::render(const PackedScene& scene, const RenderSettings& settings) {
    return impl_->render(scene, settings);
}

const DeviceInfo& VulkanRenderer::device() const { return impl_->context.info; }

const GpuTimings& VulkanRenderer::lastTimings() const { return impl_->timings; }

std::uint64_t VulkanRenderer::lastRaysCast() const { return impl_->raysCast; }

}  // namespace umbra
