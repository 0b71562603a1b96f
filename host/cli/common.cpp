// Flags and steps that several commands share.
#include <charconv>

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
    return options;
}

void SceneOverrides::addTo(CLI::App& command) {
    command.add_option("--width", width, "image width in pixels")
        ->check(CLI::Range(1, kMaxImageSize));
    command.add_option("--height", height, "image height in pixels")
        ->check(CLI::Range(1, kMaxImageSize));
    command.add_option("--samples", samples, "samples per pixel, a perfect square");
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
}

std::unique_ptr<Backend> makeBackend(const std::string& name, const GpuFlags& gpu,
                                     unsigned threads) {
    if (name == "gpu") return std::make_unique<VulkanRenderer>(gpu.options());
    if (name == "cpu") return std::make_unique<ReferenceRenderer>(threads);
    throw InputError("--backend " + name + ": expected gpu or cpu");
}

Scene loadSceneOrDefault(const std::string& scene, bool quiet) {
    if (scene.empty()) return defaultScene();
    return loadScene(scene, quiet ? Warnings([](const std::string&) {}) : Warnings(printWarning));
}

}  // namespace umbra::cli
