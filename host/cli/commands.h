#pragma once
// The sub-commands of cli.md. Each add* registers its flags on `app` and returns the
// function that runs it once the command line has been parsed; it returns the exit status
// or throws InputError / DeviceError.
#include <filesystem>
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
Command addPlanCommand(CLI::App& app);
Command addAssembleCommand(CLI::App& app);

// What SCENE may be, for each command's help (cli.md).
inline constexpr const char* kSceneHelp = "a .json scene, or a .gltf / .glb / .obj model";

// Lets `app` and its commands keep the arguments they do not take, for unknownArgument: CLI11's
// own error lists them all in one, after the positional they pushed aside.
void keepUnknownArguments(CLI::App& app);

// After parsing: the message for the first argument that no command took, if any: "unknown
// flag --widht (did you mean --width?)", with the nearest flag of that command when one is
// close, or "unexpected argument X".
std::optional<std::string> unknownArgument(const CLI::App& app);

// cli.md: an output that cannot be written is bad usage, found before rendering. Each throws
// InputError ("cannot write TARGET: REASON") unless the file could be made there: its folder
// exists and this process may write in it, and the file is not a folder. A report folder may be
// missing, with its parents (it is made then), but not be a file.
void checkOutputFile(const std::filesystem::path& file);
void checkOutputFolder(const std::filesystem::path& folder);

// A number (not NaN) in [low, high]; else "TEXT is not a WHAT in [LOW, HIGH]".
CLI::Validator numberIn(double low, double high, const std::string& what);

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

// README: one warning line (not with `quiet`) naming the flags given to `command` that its
// --backend does not use: --threads on the GPU, the GpuFlags on the CPU reference.
void warnUnusedFlags(const CLI::App& command, const std::string& backend, bool quiet);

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

    // `animationNeedsTime`: --animation only with --time (umbra plan's --frames gives the
    // times instead, and checks that itself).
    void addTo(CLI::App& command, bool animationNeedsTime = true);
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
