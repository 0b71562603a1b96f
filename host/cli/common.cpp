// Flags and steps that several commands share.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "base/errors.h"
#include "cli/commands.h"
#include "reference/raytrace.h"

namespace umbra::cli {

void GpuFlags::addTo(CLI::App& command) {
    command.add_option("--device", device, "Vulkan device index (see umbra devices)")
        ->check(CLI::NonNegativeNumber);
    command.add_option("--shader-dir", shaderDir,
                       "read the GLSL from DIR instead of the copy built into umbra");
    command.add_option("--define", defines,
                       "NAME[=VALUE]: a preprocessor definition for the shader (repeatable)");
    command.add_option("--workgroup", workgroup, "workgroup size WxH")->capture_default_str();
    command.add_flag("--no-cache", noCache,
                     "neither read nor write the cache of compiled shaders and pipelines");
}

GpuOptions GpuFlags::options() const {
    GpuOptions options;
    options.device = device;
    if (!shaderDir.empty()) options.shaderDir = shaderDir;
    for (const std::string& define : defines)
        options.defines.push_back(ShaderDefine::parse(define));
    // WxH, each a positive integer.
    const std::size_t x = workgroup.find('x');
    const auto parse = [](std::string_view text, int& value) {
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        return error == std::errc() && end == text.data() + text.size() && value > 0;
    };
    if (x == std::string::npos ||
        !parse(std::string_view(workgroup).substr(0, x), options.workgroupWidth) ||
        !parse(std::string_view(workgroup).substr(x + 1), options.workgroupHeight)) {
        throw InputError("--workgroup " + workgroup + ": expected WxH, e.g. 8x8");
    }
    options.validation = validationRequestedByEnvironment();
    options.cache = !noCache;
    return options;
}

namespace {

// shading.md §5's tone maps, by their scene-format.md names, in the spec's order.
const std::vector<std::pair<std::string, ToneMap>> kToneMapNames = {
    {"clamp", ToneMap::Clamp},           {"none", ToneMap::None},
    {"reinhard", ToneMap::Reinhard},     {"aces", ToneMap::Aces},
    {"pbrNeutral", ToneMap::PbrNeutral},
};

// Stops in [-kMaxExposure, kMaxExposure] (scene-format.md). Not CLI::Range, which lets
// "nan" through (no comparison with NaN holds) and prints its bounds as -20.000000.
const std::string kExposureRange =
    "[-" + std::to_string(int(kMaxExposure)) + ", " + std::to_string(int(kMaxExposure)) + "]";
const CLI::Validator kExposure(
    [](std::string& text) {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !(value >= -kMaxExposure && value <= kMaxExposure))
            return text + " is not a number of stops in " + kExposureRange;
        return std::string();
    },
    "FLOAT in " + kExposureRange);

}  // namespace

void SceneOverrides::addTo(CLI::App& command) {
    command.add_option("--width", width, "image width in pixels")
        ->check(CLI::Range(1, kMaxImageSize));
    command.add_option("--height", height, "image height in pixels")
        ->check(CLI::Range(1, kMaxImageSize));
    command.add_option("--samples", samples, "samples per pixel, a perfect square");
    command.add_option("--exposure", exposure, "exposure in stops (colours times 2^EV)")
        ->check(kExposure);
    command
        .add_option("--tone-map", toneMap,
                    "tone map: clamp, none (an unbounded PFM), reinhard, aces or pbrNeutral")
        ->check(CLI::IsMember(kToneMapNames));
    command.add_option("--max-depth", maxDepth, "secondary-ray depth (reflection, refraction)")
        ->check(CLI::Range(0, kMaxDepth));
}

void SceneOverrides::applyTo(Scene& scene) const {
    if (width) scene.camera.width = *width;
    if (height) scene.camera.height = *height;
    if (samples) {
        if (samplesPerAxis(*samples) == 0) {
            throw InputError("--samples: " + std::to_string(*samples) +
                             " is not a perfect square in 1.." + std::to_string(kMaxSamples));
        }
        scene.samples = *samples;
    }
    if (exposure) scene.exposure = *exposure;
    if (toneMap) {
        // addTo's check admits only these names; an unchecked caller gets InputError.
        const auto named = std::find_if(kToneMapNames.begin(), kToneMapNames.end(),
                                        [&](const auto& entry) { return entry.first == *toneMap; });
        if (named == kToneMapNames.end()) {
            throw InputError("--tone-map: unknown tone map \"" + *toneMap +
                             "\" (use clamp, none, reinhard, aces or pbrNeutral)");
        }
        scene.toneMap = named->second;
    }
    if (maxDepth) scene.maxDepth = *maxDepth;
}

namespace {

// A finite number of seconds. Not CLI11's own double parse, which takes "nan" and "inf".
const CLI::Validator kSeconds(
    [](std::string& text) {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(value))
            return text + " is not a finite number of seconds";
        return std::string();
    },
    "SECONDS");

}  // namespace

void GltfFlags::addTo(CLI::App& command) {
    command
        .add_option("--camera", options.camera,
                    "glTF on its own: the N-th camera of its scene, depth first (default 0)")
        ->check(CLI::NonNegativeNumber);
    command
        .add_option("--scene", options.scene,
                    "glTF on its own: scene N of its scenes (default: its default scene)")
        ->check(CLI::NonNegativeNumber);
    CLI::Option* time =
        command
            .add_option("--time", options.time,
                        "glTF on its own: pose it as the animation has it at SECONDS (default: "
                        "the static pose, no animation)")
            ->check(kSeconds);
    command
        .add_option("--animation", options.animation,
                    "glTF on its own, with --time: which animation (default 0)")
        ->check(CLI::NonNegativeNumber)
        ->needs(time);
}

std::unique_ptr<Backend> makeBackend(const std::string& name, const GpuFlags& gpu,
                                     unsigned threads) {
    if (name == "gpu") return std::make_unique<VulkanRenderer>(gpu.options());
    if (name == "cpu") return std::make_unique<ReferenceRenderer>(threads);
    throw InputError("--backend " + name + ": expected gpu or cpu");
}

Scene loadSceneOrDefault(const std::string& scene, bool quiet, const GltfOptions& gltf) {
    if (scene.empty()) {
        if (!gltf.empty()) {
            throw InputError("--camera, --scene, --time and --animation are for a .gltf or .glb "
                             "file rendered on its own, not the built-in default scene");
        }
        return defaultScene();
    }
    return loadScene(scene, quiet ? Warnings([](const std::string&) {}) : Warnings(printWarning),
                     gltf);
}

}  // namespace umbra::cli
