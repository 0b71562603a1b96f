#include "vulkan/vulkan_renderer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "base/errors.h"
#include "base/interruption.h"
#include "base/test_faults.h"
#include "vulkan/context.h"
#include "vulkan/pipeline_cache.h"
#include "vulkan/shader_cache.h"

namespace umbra {

namespace {

using vulkan::Context;

// A submission that has not finished by then is taken for a hung device (cli.md exit 3).
constexpr std::uint64_t kFenceTimeoutNs = 60ull * 1000 * 1000 * 1000;
// The same wait when a test injects a fence that never signals (base/test_faults.h).
constexpr std::uint64_t kInjectedFenceTimeoutNs = 1ull * 1000 * 1000 * 1000;
// Pixels per tile side at one sample, rounded to whole workgroups: small enough that no
// submission runs long (kFenceTimeoutNs, and a GPU's watchdog). With n x n samples the side
// is divided by n, and by the square root of a sample's largest likely ray tree (tilingFor),
// so every tile casts about as many rays. A CPU device (lavapipe) has no watchdog, and its
// tiles are 16 times larger: one or two per frame at 1280x720. They were made so when every
// dispatch cost lavapipe a new compile of the shader with the uniform buffer's values inlined
// (9 ms for scenes/bench/spheres.json, 45-95 ms for toycar.json); the scene's uniforms are
// now in a storage buffer, which it does not inline, and large tiles still cost nothing.
constexpr int kTileSize = 256;
constexpr int kCpuDeviceTileSize = 1024;
constexpr std::uint32_t kTimestampQueries = 2;

// Member order is destruction order reversed: the memory outlives the buffer bound to it.
struct Buffer {
    vk::raii::DeviceMemory memory = nullptr;
    vk::raii::Buffer buffer = nullptr;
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
    if (faultInjected(Fault::OutOfDeviceMemory))
        throw vk::OutOfDeviceMemoryError("vkAllocateMemory (UMBRA_TEST_FAULT)");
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
    const vk::MemoryBarrier barrier(Access::eShaderWrite | Access::eTransferWrite,
                                    Access::eShaderRead | Access::eShaderWrite |
                                        Access::eUniformRead | Access::eTransferRead |
                                        Access::eTransferWrite | Access::eHostRead);
    commands.pipelineBarrier(Stage::eComputeShader | Stage::eTransfer,
                             Stage::eComputeShader | Stage::eTransfer | Stage::eHost, {}, barrier,
                             {}, {});
}

// One array of the scene: what it holds, how big its buffer is, and the texel format the
// shader reads it in: four words per texel for arrays of the vec4-slot structs, one for
// arrays of 32-bit values.
struct SceneArray {
    const void* data = nullptr;
    vk::DeviceSize dataBytes = 0;
    vk::DeviceSize bufferBytes = 0;  // a buffer may not be empty: an empty array gets 16 bytes
    vk::Format format = vk::Format::eUndefined;
    vk::DeviceSize texelBytes = 0;
};

template <auto member>
SceneArray arrayOf(const PackedScene& scene) {
    const auto& items = scene.*member;
    using T = typename std::remove_cvref_t<decltype(items)>::value_type;
    static_assert(sizeof(T) % 16 == 0 || sizeof(T) == 4);
    const bool words = sizeof(T) == 4;
    const vk::DeviceSize bytes = items.size() * sizeof(T);
    return {items.data(), bytes, std::max<vk::DeviceSize>(16, bytes),
            words ? vk::Format::eR32Uint : vk::Format::eR32G32B32A32Uint,
            words ? vk::DeviceSize{4} : vk::DeviceSize{16}};
}

// Every binding of set 0 (shaders/layout.h), once: the descriptor-set layout, the pool, the
// buffers and the descriptor writes are all made from this table. The scene's read-only
// arrays are uniform texel buffers of 32-bit words rather than storage buffers: lavapipe
// (Mesa 22) loads from a storage buffer one lane and one component at a time, with a branch
// for each, where a texel fetch is a gather for all lanes at once (README "Benchmarks").
enum class Contents { Uniforms, SceneArray, ImageBand, RayCounter };

struct Binding {
    int binding;
    Contents contents;
    const char* name;
    SceneArray (*array)(const PackedScene&) = nullptr;  // Contents::SceneArray only

    vk::DescriptorType type() const {
        switch (contents) {
            case Contents::Uniforms:
                return vk::DescriptorType::eStorageBuffer;
            case Contents::SceneArray:
                return vk::DescriptorType::eUniformTexelBuffer;
            case Contents::ImageBand:
            case Contents::RayCounter:
                return vk::DescriptorType::eStorageBuffer;
        }
        return vk::DescriptorType::eStorageBuffer;
    }
};

constexpr Binding kBindings[] = {
    {gpu::kBindingScene, Contents::Uniforms, "umbra scene uniforms"},
    {gpu::kBindingSpheres, Contents::SceneArray, "umbra spheres", &arrayOf<&PackedScene::spheres>},
    {gpu::kBindingPlanes, Contents::SceneArray, "umbra planes", &arrayOf<&PackedScene::planes>},
    {gpu::kBindingTriangles, Contents::SceneArray, "umbra triangles",
     &arrayOf<&PackedScene::triangles>},
    {gpu::kBindingMaterials, Contents::SceneArray, "umbra materials",
     &arrayOf<&PackedScene::materials>},
    {gpu::kBindingLights, Contents::SceneArray, "umbra lights", &arrayOf<&PackedScene::lights>},
    {gpu::kBindingImage, Contents::ImageBand, "umbra image band"},
    {gpu::kBindingBvhNodes, Contents::SceneArray, "umbra BVH nodes",
     &arrayOf<&PackedScene::bvhNodes>},
    {gpu::kBindingBvhPrimitives, Contents::SceneArray, "umbra BVH primitives",
     &arrayOf<&PackedScene::bvhPrimitives>},
    {gpu::kBindingTriangleAttributes, Contents::SceneArray, "umbra triangle attributes",
     &arrayOf<&PackedScene::triangleAttributes>},
    {gpu::kBindingTextures, Contents::SceneArray, "umbra textures",
     &arrayOf<&PackedScene::textures>},
    {gpu::kBindingTexels, Contents::SceneArray, "umbra texels", &arrayOf<&PackedScene::texels>},
    {gpu::kBindingRayCounter, Contents::RayCounter, "umbra ray counter"},
    {gpu::kBindingTriangleTangents, Contents::SceneArray, "umbra triangle tangents",
     &arrayOf<&PackedScene::triangleTangents>},
};
constexpr std::size_t kBindingCount = std::size(kBindings);

// The rows of the image that one storage buffer holds: the image is rendered and read back
// band by band when it exceeds maxStorageBufferRange.
struct Banding {
    vk::DeviceSize rowBytes = 0;
    int rows = 0;
    vk::DeviceSize bytes() const { return rowBytes * rows; }
};

// The tiles of one render: each one submission, about as many rays each whatever the
// sample count.
struct Tiling {
    int width = 0;
    int height = 0;
    int total = 0;
};

// The buffers of one render, one for each entry of kBindings (in its order), and what only
// the host reads: the staging copies of the image band and of the ray counter.
struct RenderBuffers {
    std::vector<Buffer> bound;
    std::vector<vk::raii::BufferView> views;  // one per SceneArray binding, kBindings' order
    Buffer bandReadback;
    Buffer rayCounterReadback;

    const Buffer& of(Contents contents) const {
        for (std::size_t i = 0; i < kBindingCount; ++i) {
            if (kBindings[i].contents == contents) return bound[i];
        }
        throw std::logic_error("no binding holds that");
    }
};

// The descriptor set of one render, with the pool it came from.
struct Descriptors {
    vk::raii::DescriptorPool pool = nullptr;
    vk::raii::DescriptorSets sets = nullptr;
    const vk::raii::DescriptorSet& set() const { return sets.front(); }
};

// A scene's buffers kept after its render (RenderSettings::keepScene), for the next render
// of the same PackedScene: its address, and its arrays as they were uploaded.
struct KeptScene {
    const PackedScene* scene = nullptr;
    std::vector<SceneArray> arrays;
    vk::DeviceSize bandBytes = 0;
    RenderBuffers buffers;
    Descriptors descriptors;

    bool holds(const PackedScene& other, std::span<const SceneArray> otherArrays,
               const Banding& banding) const {
        if (&other != scene || banding.bytes() != bandBytes) return false;
        return std::equal(arrays.begin(), arrays.end(), otherArrays.begin(), otherArrays.end(),
                          [](const SceneArray& a, const SceneArray& b) {
                              return a.data == b.data && a.dataBytes == b.dataBytes;
                          });
    }
};

// Adds `part` to `sum`; the sum keeps the clock of its parts.
void accumulate(Timing& sum, const Timing& part) {
    sum.seconds += part.seconds;
    sum.clock = part.clock;
}

// The user's defines, and UMBRA_NO_SUBGROUP_ARITHMETIC on a device whose compute shaders lack
// the subgroupAdd that raytrace.comp counts rays with (Vulkan 1.1 requires the basic subgroup
// operations in compute shaders, not the arithmetic ones).
std::vector<ShaderDefine> shaderDefines(const GpuOptions& options,
                                        const vk::raii::PhysicalDevice& device) {
    std::vector<ShaderDefine> defines = options.defines;
    const bool given = std::any_of(defines.begin(), defines.end(), [](const ShaderDefine& d) {
        return d.name == "UMBRA_NO_SUBGROUP_ARITHMETIC";
    });
    if (given) return defines;
    const auto properties = device.getProperties2<vk::PhysicalDeviceProperties2,
                                                  vk::PhysicalDeviceSubgroupProperties>();
    const auto& subgroup = properties.get<vk::PhysicalDeviceSubgroupProperties>();
    const vk::SubgroupFeatureFlags needed =
        vk::SubgroupFeatureFlagBits::eBasic | vk::SubgroupFeatureFlagBits::eArithmetic;
    if (!(subgroup.supportedStages & vk::ShaderStageFlagBits::eCompute) ||
        (subgroup.supportedOperations & needed) != needed) {
        defines.push_back(ShaderDefine::parse("UMBRA_NO_SUBGROUP_ARITHMETIC"));
    }
    return defines;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// What the shader is specialized for (raytrace.comp's constants 2 to 4): the surface tests
// some primitive needs, whether any hit may have child rays, and the scene's kScene* features.
struct SceneShape {
    int surfaceTests = 0;
    bool spawnsRays = false;
    int features = 0;
    auto operator<=>(const SceneShape&) const = default;
};

}  // namespace

struct VulkanRenderer::Impl {
    Impl(const GpuOptions& options);

    // The steps of one render, in order.
    std::vector<SceneArray> sceneArrays(const PackedScene& scene) const;  // kBindings' order
    Banding bandingFor(int width, int height) const;
    Tiling tilingFor(const PackedScene& scene, const Region& region) const;
    const vk::raii::Pipeline& pipelineFor(const PackedScene& scene);
    vk::raii::Pipeline makePipeline(const SceneShape& shape) const;
    void checkMemory(std::span<const SceneArray> arrays, const Banding& banding) const;
    RenderBuffers createBuffers(std::span<const SceneArray> arrays, const Banding& banding) const;
    Timing upload(const RenderBuffers& buffers, const gpu::SceneUniforms& uniforms,
                  std::span<const SceneArray> arrays, bool arraysToo);
    Descriptors bindDescriptors(const RenderBuffers& buffers) const;
    Timing dispatchTile(const vk::raii::Pipeline& pipeline, const Descriptors& descriptors,
                        const gpu::TileConstants& tile, int width, int height);
    Timing readBand(const RenderBuffers& buffers, const Region& region, int bandStart,
                    int bandEnd, bool last, Image& image);
    std::uint64_t raysCounted(const RenderBuffers& buffers) const;

    void checkOptions() const;
    void submitAndWait(const std::function<void(const vk::raii::CommandBuffer&)>& record,
                       const char* what);
    double elapsedSeconds() const;  // between the two timestamps of the last submission
    Image render(const PackedScene& scene, const RenderSettings& settings, RenderStats& stats);

    GpuOptions options;
    Context context;
    vk::PhysicalDeviceLimits limits;
    bool timestamps = false;
    bool cpuDevice = false;  // lavapipe, llvmpipe's Vulkan: tilingFor
    vk::raii::DescriptorSetLayout setLayout = nullptr;
    vk::raii::PipelineLayout pipelineLayout = nullptr;
    std::vector<std::uint32_t> spirv;  // raytrace.comp with --define's, before specialization
    vk::raii::ShaderModule module = nullptr;  // the plain SPIR-V, for a GPU's driver
    std::optional<DiskCache> cache;  // none with --no-cache or no folder to keep it in
    vulkan::PipelineCache pipelineCache;
    // One pipeline per SceneShape that scenes have had, built when a scene first needs it.
    std::map<SceneShape, vk::raii::Pipeline> pipelines;
    vk::raii::CommandPool commandPool = nullptr;
    vk::raii::QueryPool queryPool = nullptr;
    std::optional<KeptScene> kept;  // the last render's scene, if it asked to keep it
};

VulkanRenderer::Impl::Impl(const GpuOptions& chosen)
    : options(chosen), context(chosen.device, chosen.validation) {
    limits = context.physicalDevice.getProperties().limits;
    cpuDevice = context.physicalDevice.getProperties().deviceType == vk::PhysicalDeviceType::eCpu;
    checkOptions();
    const ShaderSources sources =
        options.shaderDir ? ShaderSources(*options.shaderDir) : ShaderSources();
    if (options.cache) {
        if (auto folder = cacheFolderFromEnvironment()) cache.emplace(std::move(*folder));
    }
    spirv = compileComputeShaderCached(sources, "raytrace.comp",
                                       shaderDefines(options, context.physicalDevice),
                                       cache ? &*cache : nullptr)
                .spirv;
    try {
        std::vector<vk::DescriptorSetLayoutBinding> bindings;
        for (const Binding& binding : kBindings) {
            bindings.emplace_back(binding.binding, binding.type(), 1,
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

        // A CPU device gets a module per scene shape instead (makePipeline).
        if (!cpuDevice) {
            module = vk::raii::ShaderModule(context.device, vk::ShaderModuleCreateInfo({}, spirv));
            context.name(module, "raytrace.comp");
        }

        pipelineCache =
            vulkan::PipelineCache(context.device, context.physicalDevice.getProperties(), cache);
        if (*pipelineCache.object()) context.name(pipelineCache.object(), "umbra pipeline cache");

        commandPool = vk::raii::CommandPool(
            context.device,
            vk::CommandPoolCreateInfo(vk::CommandPoolCreateFlagBits::eResetCommandBuffer |
                                          vk::CommandPoolCreateFlagBits::eTransient,
                                      context.queueFamily));
        context.name(commandPool, "umbra command pool");

        const auto families = context.physicalDevice.getQueueFamilyProperties();
        timestamps =
            families[context.queueFamily].timestampValidBits > 0 && limits.timestampPeriod > 0.0f;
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

// DESIGN.md: the workgroup size is a specialization constant (ids 0 and 1); ids 2 to 4 are
// the scene's shape (raytrace.comp sceneSurfaceTests, sceneSpawnsRays, sceneFeatures).
vk::raii::Pipeline VulkanRenderer::Impl::makePipeline(const SceneShape& shape) const {
    const std::uint32_t constants[5] = {static_cast<std::uint32_t>(options.workgroupWidth),
                                        static_cast<std::uint32_t>(options.workgroupHeight),
                                        static_cast<std::uint32_t>(shape.surfaceTests),
                                        shape.spawnsRays ? VK_TRUE : VK_FALSE,
                                        static_cast<std::uint32_t>(shape.features)};
    const vk::SpecializationMapEntry entries[5] = {
        {0, 0, 4}, {1, 4, 4}, {2, 8, 4}, {3, 12, 4}, {4, 16, 4}};
    const vk::SpecializationInfo specialization(5, entries, sizeof(constants), constants);
    // lavapipe's pipeline build inlines and processes the whole shader before it drops what
    // the constants make dead, so it takes time and memory in proportion to all of it: give
    // it the shader specialized to this shape instead (README "Start-up cache"). The constants
    // stay in `specialization`, where the frozen module ignores them.
    vk::raii::ShaderModule specialized = nullptr;
    if (cpuDevice) {
        std::vector<SpecializationValue> values;
        for (std::uint32_t id = 0; id < 5; ++id) values.push_back({id, constants[id]});
        const std::vector<std::uint32_t> code =
            specializeSpirvCached(spirv, values, cache ? &*cache : nullptr).spirv;
        specialized =
            vk::raii::ShaderModule(context.device, vk::ShaderModuleCreateInfo({}, code));
        context.name(specialized, "raytrace.comp, specialized");
    }
    const vk::PipelineShaderStageCreateInfo stage({}, vk::ShaderStageFlagBits::eCompute,
                                                  cpuDevice ? *specialized : *module, "main",
                                                  &specialization);
    vk::raii::Pipeline pipeline(context.device, pipelineCache.object(),
                                vk::ComputePipelineCreateInfo({}, stage, *pipelineLayout));
    context.name(pipeline, "umbra raytrace pipeline, surface tests " +
                               std::to_string(shape.surfaceTests) + ", features " +
                               std::to_string(shape.features) +
                               (shape.spawnsRays ? ", secondary rays" : ""));
    return pipeline;
}

const vk::raii::Pipeline& VulkanRenderer::Impl::pipelineFor(const PackedScene& scene) {
    const SceneShape shape{scene.uniforms.tracing.z, scene.uniforms.tracing.w != 0,
                           scene.features};
    auto found = pipelines.find(shape);
    if (found == pipelines.end()) {
        try {
            found = pipelines.emplace(shape, makePipeline(shape)).first;
            pipelineCache.save();  // what the driver compiled, for the next process
        } catch (const vk::SystemError&) {
            vulkan::rethrowAsDeviceError("creating the raytrace pipeline failed");
        }
    }
    return found->second;
}

void VulkanRenderer::Impl::checkOptions() const {
    // A tile is at most kCpuDeviceTileSize pixels square: at most that many workgroups per axis
    // (Vulkan guarantees 65535, so this guards against a broken driver only).
    if (static_cast<std::uint32_t>(kCpuDeviceTileSize) > limits.maxComputeWorkGroupCount[0] ||
        static_cast<std::uint32_t>(kCpuDeviceTileSize) > limits.maxComputeWorkGroupCount[1]) {
        throw DeviceError(context.info.name + " dispatches fewer than " +
                          std::to_string(kCpuDeviceTileSize) + " workgroups per axis");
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

// The arrays of the scene, one for each SceneArray entry of kBindings. Each must fit one
// texel buffer.
std::vector<SceneArray> VulkanRenderer::Impl::sceneArrays(const PackedScene& scene) const {
    std::vector<SceneArray> arrays(kBindingCount);
    for (std::size_t i = 0; i < kBindingCount; ++i) {
        if (kBindings[i].contents != Contents::SceneArray) continue;
        arrays[i] = kBindings[i].array(scene);
        const vk::DeviceSize texels = arrays[i].bufferBytes / arrays[i].texelBytes;
        if (texels > limits.maxTexelBufferElements) {
            throw DeviceError(std::string(kBindings[i].name) + " need a texel buffer of " +
                              std::to_string(texels) + " texels of " +
                              std::to_string(arrays[i].texelBytes) + " bytes; " +
                              context.info.name + " allows " +
                              std::to_string(limits.maxTexelBufferElements));
        }
    }
    return arrays;
}

Banding VulkanRenderer::Impl::bandingFor(int width, int height) const {
    Banding banding;
    banding.rowBytes = static_cast<vk::DeviceSize>(width) * sizeof(glm::vec4);
    banding.rows = static_cast<int>(
        std::min<vk::DeviceSize>(height, limits.maxStorageBufferRange / banding.rowBytes));
    if (options.maxBandRows > 0) banding.rows = std::min(banding.rows, options.maxBandRows);
    return banding;
}

namespace {

// shading.md §7: a sample of a scene whose hits may have children traces a ray tree; two
// rays per level is what mirrors and glass together typically give (the budget of 64 is
// the worst case, far from the typical).
int likelyRaysPerSample(const PackedScene& scene) {
    return scene.uniforms.tracing.w != 0 ? 2 * scene.uniforms.tracing.y + 1 : 1;
}

}  // namespace

Tiling VulkanRenderer::Impl::tilingFor(const PackedScene& scene, const Region& region) const {
    const double samplesPerSide =
        scene.uniforms.image.z * std::sqrt(static_cast<double>(likelyRaysPerSample(scene)));
    const int tileSize = cpuDevice ? kCpuDeviceTileSize : kTileSize;
    const int side = std::max(1, static_cast<int>(tileSize / samplesPerSide));
    Tiling tiling;
    tiling.width = std::max(1, side / options.workgroupWidth) * options.workgroupWidth;
    tiling.height = std::max(1, side / options.workgroupHeight) * options.workgroupHeight;
    tiling.total = ((region.width + tiling.width - 1) / tiling.width) *
                   ((region.height + tiling.height - 1) / tiling.height);
    return tiling;
}

// Refuses, with the numbers, a render whose buffers cannot fit the device's memory heaps,
// rather than letting an allocation fail half-way.
void VulkanRenderer::Impl::checkMemory(std::span<const SceneArray> arrays,
                                       const Banding& banding) const {
    vk::DeviceSize needed = 2 * banding.bytes() + sizeof(gpu::SceneUniforms) +  // + read-back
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

RenderBuffers VulkanRenderer::Impl::createBuffers(std::span<const SceneArray> arrays,
                                                  const Banding& banding) const {
    using Usage = vk::BufferUsageFlagBits;
    RenderBuffers buffers;
    for (std::size_t i = 0; i < kBindingCount; ++i) {
        const Binding& binding = kBindings[i];
        switch (binding.contents) {
            case Contents::Uniforms:
                buffers.bound.push_back(createBuffer(context, sizeof(gpu::SceneUniforms),
                                                     Usage::eStorageBuffer | Usage::eTransferDst,
                                                     false, binding.name));
                break;
            case Contents::SceneArray:
                buffers.bound.push_back(createBuffer(
                    context, arrays[i].bufferBytes,
                    Usage::eUniformTexelBuffer | Usage::eTransferDst, false, binding.name));
                buffers.views.emplace_back(
                    context.device, vk::BufferViewCreateInfo({}, *buffers.bound.back().buffer,
                                                             arrays[i].format, 0, VK_WHOLE_SIZE));
                context.name(buffers.views.back(), std::string(binding.name) + " view");
                break;
            case Contents::ImageBand:
                buffers.bound.push_back(createBuffer(context, banding.bytes(),
                                                     Usage::eStorageBuffer | Usage::eTransferSrc,
                                                     false, binding.name));
                break;
            case Contents::RayCounter:
                // Device-local, so that the shader's atomics stay on the device.
                buffers.bound.push_back(
                    createBuffer(context, sizeof(gpu::RayCounter),
                                 Usage::eStorageBuffer | Usage::eTransferDst | Usage::eTransferSrc,
                                 false, binding.name));
                break;
        }
    }
    buffers.bandReadback =
        createBuffer(context, banding.bytes(), Usage::eTransferDst, true, "umbra image read-back");
    buffers.rayCounterReadback = createBuffer(context, sizeof(gpu::RayCounter), Usage::eTransferDst,
                                              true, "umbra ray counter read-back");
    return buffers;
}

// One staging buffer, one copy per array (unless the buffers hold them already: arraysToo
// false); the uniforms always, and the ray counter starts at 0.
Timing VulkanRenderer::Impl::upload(const RenderBuffers& buffers,
                                    const gpu::SceneUniforms& uniforms,
                                    std::span<const SceneArray> arrays, bool arraysToo) {
    vk::DeviceSize stagingBytes = sizeof(uniforms);
    if (arraysToo) {
        for (const SceneArray& array : arrays) stagingBytes += array.bufferBytes;
    }
    const Buffer staging = createBuffer(
        context, stagingBytes, vk::BufferUsageFlagBits::eTransferSrc, true, "umbra upload staging");
    auto* bytes = static_cast<char*>(staging.mapped);
    std::memset(bytes, 0, stagingBytes);
    std::memcpy(bytes, &uniforms, sizeof(uniforms));
    std::vector<vk::BufferCopy> copies(kBindingCount);  // kBindings' order
    vk::DeviceSize offset = sizeof(uniforms);
    for (std::size_t i = 0; i < kBindingCount; ++i) {
        if (kBindings[i].contents == Contents::Uniforms) {
            copies[i] = vk::BufferCopy(0, 0, sizeof(uniforms));
        } else if (kBindings[i].contents == Contents::SceneArray && arraysToo) {
            if (arrays[i].dataBytes > 0)
                std::memcpy(bytes + offset, arrays[i].data, arrays[i].dataBytes);
            copies[i] = vk::BufferCopy(offset, 0, arrays[i].bufferBytes);
            offset += arrays[i].bufferBytes;
        }
    }
    const auto start = std::chrono::steady_clock::now();  // the copies, as umbra bench times them
    submitAndWait(
        [&](const vk::raii::CommandBuffer& commands) {
            for (std::size_t i = 0; i < kBindingCount; ++i) {
                if (copies[i].size == 0) continue;
                commands.copyBuffer(*staging.buffer, *buffers.bound[i].buffer, copies[i]);
            }
            commands.fillBuffer(*buffers.of(Contents::RayCounter).buffer, 0, VK_WHOLE_SIZE, 0);
        },
        "the upload");
    return {secondsSince(start), Clock::Host};
}

Descriptors VulkanRenderer::Impl::bindDescriptors(const RenderBuffers& buffers) const {
    std::vector<vk::DescriptorPoolSize> poolSizes;
    for (const Binding& binding : kBindings) {
        const auto same = std::find_if(poolSizes.begin(), poolSizes.end(), [&](const auto& size) {
            return size.type == binding.type();
        });
        if (same == poolSizes.end()) {
            poolSizes.emplace_back(binding.type(), 1);
        } else {
            ++same->descriptorCount;
        }
    }
    Descriptors descriptors;
    descriptors.pool = vk::raii::DescriptorPool(
        context.device, vk::DescriptorPoolCreateInfo(
                            vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, poolSizes));
    context.name(descriptors.pool, "umbra descriptor pool");
    descriptors.sets = vk::raii::DescriptorSets(
        context.device, vk::DescriptorSetAllocateInfo(*descriptors.pool, *setLayout));
    context.name(descriptors.set(), "umbra scene descriptor set");

    // One slot per binding, filled in place: the writes point into these arrays.
    std::array<vk::DescriptorBufferInfo, kBindingCount> bufferInfos;
    std::array<vk::BufferView, kBindingCount> viewHandles;
    std::vector<vk::WriteDescriptorSet> writes;
    std::size_t view = 0;
    for (std::size_t i = 0; i < kBindingCount; ++i) {
        const Binding& binding = kBindings[i];
        if (binding.contents == Contents::SceneArray) {
            viewHandles[i] = *buffers.views[view++];
            writes.emplace_back(*descriptors.set(), binding.binding, 0, binding.type(), nullptr,
                                nullptr, viewHandles[i]);
        } else {
            bufferInfos[i] = vk::DescriptorBufferInfo(*buffers.bound[i].buffer, 0, VK_WHOLE_SIZE);
            writes.emplace_back(*descriptors.set(), binding.binding, 0, binding.type(), nullptr,
                                bufferInfos[i]);
        }
    }
    context.device.updateDescriptorSets(writes, {});
    return descriptors;
}

Timing VulkanRenderer::Impl::dispatchTile(const vk::raii::Pipeline& pipeline,
                                          const Descriptors& descriptors,
                                          const gpu::TileConstants& tile, int width, int height) {
    const auto start = std::chrono::steady_clock::now();
    submitAndWait(
        [&](const vk::raii::CommandBuffer& commands) {
            commands.bindPipeline(vk::PipelineBindPoint::eCompute, *pipeline);
            commands.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *pipelineLayout, 0,
                                        *descriptors.set(), {});
            commands.pushConstants<gpu::TileConstants>(*pipelineLayout,
                                                       vk::ShaderStageFlagBits::eCompute, 0, tile);
            commands.dispatch((width + options.workgroupWidth - 1) / options.workgroupWidth,
                              (height + options.workgroupHeight - 1) / options.workgroupHeight, 1);
        },
        "a tile");
    if (timestamps) return {elapsedSeconds(), Clock::Device};
    return {secondsSince(start), Clock::Host};
}

// Copies rows bandStart..bandEnd (of the full image) of the image band into `image`, the
// image of `region`; with the last band, the ray counter too.
Timing VulkanRenderer::Impl::readBand(const RenderBuffers& buffers, const Region& region,
                                      int bandStart, int bandEnd, bool last, Image& image) {
    const auto start = std::chrono::steady_clock::now();
    const int width = image.width;
    const vk::DeviceSize bytes =
        static_cast<vk::DeviceSize>(width) * sizeof(glm::vec4) * (bandEnd - bandStart);
    submitAndWait(
        [&](const vk::raii::CommandBuffer& commands) {
            commands.copyBuffer(*buffers.of(Contents::ImageBand).buffer,
                                *buffers.bandReadback.buffer, vk::BufferCopy(0, 0, bytes));
            if (last) {
                commands.copyBuffer(*buffers.of(Contents::RayCounter).buffer,
                                    *buffers.rayCounterReadback.buffer,
                                    vk::BufferCopy(0, 0, sizeof(gpu::RayCounter)));
            }
        },
        "the read-back");
    const auto* pixels = static_cast<const glm::vec4*>(buffers.bandReadback.mapped);
    for (int y = bandStart; y < bandEnd; ++y) {
        for (int x = 0; x < width; ++x) {
            image.at(x, y - region.y) =
                glm::vec3(pixels[static_cast<std::size_t>(y - bandStart) * width + x]);
        }
    }
    return {secondsSince(start), Clock::Host};
}

std::uint64_t VulkanRenderer::Impl::raysCounted(const RenderBuffers& buffers) const {
    gpu::RayCounter counter;
    std::memcpy(&counter, buffers.rayCounterReadback.mapped, sizeof(counter));
    return (std::uint64_t(counter.rays.y) << 32) | counter.rays.x;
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
    if (faultInjected(Fault::DeviceLost))
        throw vk::DeviceLostError("vkQueueSubmit (UMBRA_TEST_FAULT)");
    const bool neverSignals = faultInjected(Fault::FenceNeverSignals);
    if (!neverSignals) context.queue.submit(vk::SubmitInfo({}, {}, handle), *fence);
    const std::uint64_t timeout = neverSignals ? kInjectedFenceTimeoutNs : kFenceTimeoutNs;
    if (context.device.waitForFences(*fence, VK_TRUE, timeout) != vk::Result::eSuccess) {
        throw DeviceError(std::string(what) + " did not finish within " +
                          std::to_string(timeout / 1000000000ull) + " s (fence time-out)");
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

Image VulkanRenderer::Impl::render(const PackedScene& scene, const RenderSettings& settings,
                                   RenderStats& stats) {
    const Region region = regionOf(scene, settings);
    Image image(region.width, region.height, imageKindOf(settings.aov));
    const std::vector<SceneArray> arrays = sceneArrays(scene);
    const Banding banding = bandingFor(region.width, region.height);
    checkMemory(arrays, banding);
    const Tiling tiling = tilingFor(scene, region);
    const vk::raii::Pipeline& pipeline = pipelineFor(scene);

    gpu::SceneUniforms uniforms = scene.uniforms;
    uniforms.options.x = aovConstant(settings.aov);
    try {
        // The buffers of the scene kept by the last render, if this is that scene unchanged;
        // else new ones, kept after this render if the caller asks.
        const bool reuse = settings.keepScene && kept && kept->holds(scene, arrays, banding);
        if (!reuse) {
            kept.reset();  // before the new buffers take their memory
            KeptScene fresh{&scene, arrays, banding.bytes(), createBuffers(arrays, banding), {}};
            fresh.descriptors = bindDescriptors(fresh.buffers);
            kept = std::move(fresh);
        }
        const RenderBuffers& buffers = kept->buffers;
        const Descriptors& descriptors = kept->descriptors;
        stats.upload = upload(buffers, uniforms, arrays, !reuse);

        // Tiles, band by band; each band read back before the next.
        const int columnEnd = region.x + region.width;
        const int rowEnd = region.y + region.height;
        int tilesDone = 0;
        for (int bandStart = region.y; bandStart < rowEnd; bandStart += banding.rows) {
            const int bandEnd = std::min(rowEnd, bandStart + banding.rows);
            for (int y = bandStart; y < bandEnd; y += tiling.height) {
                for (int x = region.x; x < columnEnd; x += tiling.width) {
                    const gpu::TileConstants tile{
                        glm::ivec4(x, y, 0, 0), glm::ivec4(region.x, bandStart, columnEnd, bandEnd)};
                    accumulate(stats.shader,
                               dispatchTile(pipeline, descriptors, tile,
                                            std::min(tiling.width, columnEnd - x),
                                            std::min(tiling.height, bandEnd - y)));
                    if (settings.progress) {
                        settings.progress(std::min(1.0, double(++tilesDone) / tiling.total));
                    }
                    throwIfInterrupted();
                }
            }
            accumulate(stats.readback,
                       readBand(buffers, region, bandStart, bandEnd, bandEnd == rowEnd, image));
        }
        stats.rays = raysCounted(buffers);
        if (!settings.keepScene) kept.reset();
    } catch (const vk::SystemError&) {
        kept.reset();
        vulkan::rethrowAsDeviceError("rendering on " + context.info.name + " failed");
    }
    context.checkValidation();
    return image;
}

VulkanRenderer::VulkanRenderer(const GpuOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}

VulkanRenderer::~VulkanRenderer() = default;

Image VulkanRenderer::renderImage(const PackedScene& scene, const RenderSettings& settings,
                                  RenderStats& stats) {
    return impl_->render(scene, settings, stats);
}

std::string VulkanRenderer::device() const {
    return impl_->context.info.name;
}

std::string VulkanRenderer::driver() const {
    return impl_->context.info.driver;
}

const DeviceInfo& VulkanRenderer::deviceInfo() const {
    return impl_->context.info;
}

}  // namespace umbra
