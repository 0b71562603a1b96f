#pragma once
// The sub-commands of cli.md. Each add* registers its flags on `app` and returns the
// function that runs it once the command line has been parsed; it returns the exit status
// or throws InputError / DeviceError.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "backend/backend.h"
#include "scene/scene.h"
#include "vulkan/vulkan_renderer.h"

namespace umbra::cli {

using Command = std::function<int()>;

Command addRenderCommand(CLI::App& app);
Command addCompareCommand(CLI::App& app);
Command addDevicesCommand(CLI::App& app);
Command addBenchCommand(CLI::App& app);

// The shader-experiment and device flags shared by render, compare and bench (cli.md).
struct GpuFlags {
    std::optional<int> device;
    std::string shaderDir;
    std::vector<std::string> defines;
    std::string workgroup = "8x8";
    bool noCache = false;  // --no-cache: GpuOptions::cache off

    void addTo(CLI::App& command);
    GpuOptions options() const;  // throws InputError for a malformed value
};

// The flags shared by render, compare and bench that override the scene's values (cli.md):
// image size, samples, exposure, tone map and secondary-ray depth. addTo checks each range
// as the command line is parsed.
struct SceneOverrides {
    std::optional<int> width;
    std::optional<int> height;
    std::optional<int> samples;
    std::optional<float> exposure;       // stops
    std::optional<std::string> toneMap;  // a name of shading.md §5
    std::optional<int> maxDepth;

    void addTo(CLI::App& command);
    void applyTo(Scene& scene) const;  // throws InputError for a bad sample count
};

// The glTF choices of a model rendered on its own: --camera N and --scene N (cli.md), and
// --time SECONDS with --animation N (README). Bad usage for any other input (scene.h).
struct GltfFlags {
    GltfOptions options;

    void addTo(CLI::App& command);
};

// The backend that --backend names: "gpu", on the device and with the shader of `gpu`, or
// "cpu", the CPU reference with `threads` threads (0: every core).
std::unique_ptr<Backend> makeBackend(const std::string& name, const GpuFlags& gpu,
                                     unsigned threads = 0);

// SCENE, or the built-in default scene when it is empty (then `gltf` must be empty).
// `quiet` (cli.md --quiet) drops the loaders' warnings.
Scene loadSceneOrDefault(const std::string& scene, bool quiet = false,
                         const GltfOptions& gltf = {});

}  // namespace umbra::cli
