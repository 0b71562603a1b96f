#pragma once
// The Vulkan compute backend (DESIGN.md "Vulkan"): uploads a PackedScene, runs
// shaders/raytrace.comp in tiles, reads the image back. Vulkan-Hpp stays inside
// host/vulkan/ (it is slow to compile), so this header shows none of it.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "backend/backend.h"
#include "vulkan/shader_compiler.h"

namespace umbra {

struct GpuOptions {
    std::optional<int> device;  // index of listDevices(); default: cli.md's choice
    std::optional<std::filesystem::path> shaderDir;  // default: the shaders built in
    std::vector<ShaderDefine> defines;
    int workgroupWidth = 8;  // specialization constants 0 and 1
    int workgroupHeight = 8;
    bool validation = false;  // VK_LAYER_KHRONOS_validation; any message is an error
    // The SPIR-V and pipeline caches in cacheFolderFromEnvironment() (README "Start-up
    // cache"); false (--no-cache): neither read nor written.
    bool cache = true;
    // The most rows of the image one band holds; 0: as many as maxStorageBufferRange allows.
    // Tests set it to render across bands without a huge image.
    int maxBandRows = 0;
};

// UMBRA_VALIDATION=1 in the environment (cli.md "Environment").
bool validationRequestedByEnvironment();

struct DeviceInfo {
    int index = 0;
    std::string name;
    std::string type;  // discrete, integrated, virtual, cpu, other
    std::string driver;
    std::string apiVersion;
};

// Every Vulkan device, in the order that --device N counts. Throws DeviceError when there
// is no Vulkan loader.
std::vector<DeviceInfo> listDevices(bool validation);

// The Vulkan compute backend. Its stats: upload and read-back on the host's wall clock
// (each a submission waited for), the shader time from timestamp queries around every
// tile's dispatch (the host's wall clock where the queue has no timestamps), and the rays
// counted by the shader (layout.h RayCounter).
class VulkanRenderer final : public Backend {
public:
    // Creates the instance, picks the device, compiles the shader and builds the pipeline.
    // Throws DeviceError (no device, Vulkan failure) or InputError (shader, options).
    explicit VulkanRenderer(const GpuOptions& options);
    ~VulkanRenderer() override;
    VulkanRenderer(const VulkanRenderer&) = delete;
    VulkanRenderer& operator=(const VulkanRenderer&) = delete;

    std::string name() const override { return "gpu"; }
    std::string device() const override;
    std::string driver() const override;
    const DeviceInfo& deviceInfo() const;

protected:
    Image renderImage(const PackedScene& scene, const RenderSettings& settings,
                      RenderStats& stats) override;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace umbra
