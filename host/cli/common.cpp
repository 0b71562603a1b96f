// Flags and steps that several commands share.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <system_error>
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

void warnUnusedFlags(const CLI::App& command, const std::string& backend, bool quiet) {
    // On the CPU reference, GpuFlags::addTo's flags.
    const std::vector<std::string> unused =
        backend == "cpu" ? std::vector<std::string>{"--device", "--shader-dir", "--define",
                                                    "--workgroup", "--no-cache"}
                         : std::vector<std::string>{"--threads"};
    std::string given;
    int count = 0;
    for (const std::string& flag : unused) {
        if (command.count(flag) == 0) continue;
        given += (count++ == 0 ? "" : ", ") + flag;
    }
    if (quiet || count == 0) return;
    printWarning(given + (count == 1 ? " is" : " are") + " not used by --backend " + backend +
                 ", ignored");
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

// Insertions, deletions, substitutions and swaps of two neighbours, each one edit (optimal
// string alignment): "widht" is one edit from "width".
std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        for (std::size_t j = 1; j <= b.size(); ++j) {
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1,
                                d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    }
    return d[a.size()][b.size()];
}

// The flag of `command` nearest to `typed` ("--widht=100", "-width"), compared without dashes
// or value; empty when none is close: at most 2 edits, and fewer than half the longer
// name's letters (so that -x does not become -o).
std::string nearestFlag(const std::string& typed, const CLI::App& command) {
    const std::size_t first = std::min(typed.find_first_not_of('-'), typed.size());
    const std::string name = typed.substr(first, typed.find('=') - first);
    std::string nearest;
    std::size_t best = 3;
    const auto consider = [&](const std::string& dashes, const std::string& candidate) {
        const std::size_t distance = editDistance(name, candidate);
        if (distance < best && 2 * distance < std::max(name.size(), candidate.size())) {
            best = distance;
            nearest = dashes + candidate;
        }
    };
    for (const CLI::Option* option : command.get_options()) {
        for (const std::string& candidate : option->get_lnames()) consider("--", candidate);
        for (const std::string& candidate : option->get_snames()) consider("-", candidate);
    }
    return nearest;
}

// The first argument `command` did not take, as unknownArgument says it.
std::optional<std::string> unknownArgumentOf(const CLI::App& command) {
    bool positional = false;  // after "--", which CLI11 keeps among them
    for (const std::string& argument : command.remaining(false)) {
        if (argument == "--" && !positional) {
            positional = true;
            continue;
        }
        const bool flag = !positional && argument.size() > 1 && argument[0] == '-' &&
                          !std::isdigit(static_cast<unsigned char>(argument[1]));
        if (!flag) return "unexpected argument " + argument;
        const std::string nearest = nearestFlag(argument, command);
        return "unknown flag " + argument.substr(0, argument.find('=')) +
               (nearest.empty() ? "" : " (did you mean " + nearest + "?)");
    }
    return std::nullopt;
}

// The bound of a range, for a message: "20", "0.001".
std::string boundText(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
}

// Throws unless `folder` is a folder in which this process may make files, for `target`.
void checkWritableFolder(const std::filesystem::path& folder, const std::filesystem::path& target) {
    const auto fail = [&](const std::string& reason) {
        throw InputError("cannot write " + target.string() + ": " + reason);
    };
    const std::string name = folder == target ? "" : folder.string() + ": ";
    std::error_code error;
    const std::filesystem::file_status status = std::filesystem::status(folder, error);
    if (!std::filesystem::exists(status)) fail(name + "no such folder");
    if (!std::filesystem::is_directory(status)) fail(name + "not a folder");
    if (::access(folder.c_str(), W_OK | X_OK) != 0)
        fail(name + std::generic_category().message(errno));
}

// shading.md §5's tone maps, by their scene-format.md names, in the spec's order.
const std::vector<std::pair<std::string, ToneMap>> kToneMapNames = {
    {"clamp", ToneMap::Clamp},           {"none", ToneMap::None},
    {"reinhard", ToneMap::Reinhard},     {"aces", ToneMap::Aces},
    {"pbrNeutral", ToneMap::PbrNeutral},
};

}  // namespace

void SceneOverrides::addTo(CLI::App& command) {
    command.add_option("--width", width, "image width in pixels")
        ->check(CLI::Range(1, kMaxImageSize));
    command.add_option("--height", height, "image height in pixels")
        ->check(CLI::Range(1, kMaxImageSize));
    command.add_option("--samples", samples, "samples per pixel, a perfect square");
    command.add_option("--exposure", exposure, "exposure in stops (colours times 2^EV)")
        ->check(numberIn(-kMaxExposure, kMaxExposure, "a number of stops"));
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

void GltfFlags::addTo(CLI::App& command, bool animationNeedsTime) {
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
    CLI::Option* animation =
        command
            .add_option("--animation", options.animation,
                        "glTF on its own, with --time: which animation (default 0)")
            ->check(CLI::NonNegativeNumber);
    if (animationNeedsTime) animation->needs(time);
}

void keepUnknownArguments(CLI::App& app) {
    app.allow_extras();
    for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; }))
        command->allow_extras();
}

std::optional<std::string> unknownArgument(const CLI::App& app) {
    if (auto unknown = unknownArgumentOf(app)) return unknown;
    for (const CLI::App* command : app.get_subcommands()) {
        if (auto unknown = unknownArgumentOf(*command)) return unknown;
    }
    return std::nullopt;
}

void checkOutputFile(const std::filesystem::path& file) {
    std::error_code error;
    if (std::filesystem::is_directory(file, error))
        throw InputError("cannot write " + file.string() + ": is a folder");
    checkWritableFolder(file.has_parent_path() ? file.parent_path() : ".", file);
}

void checkOutputFolder(const std::filesystem::path& folder) {
    // The folder, or where it does not exist yet, the nearest one above it that does.
    std::filesystem::path existing = folder;
    std::error_code error;
    while (!existing.empty() && !std::filesystem::exists(existing, error))
        existing = existing.parent_path();
    checkWritableFolder(existing.empty() ? "." : existing, folder);
}

CLI::Validator numberIn(double low, double high, const std::string& what) {
    // Not CLI::Range, which lets "nan" through (no comparison with NaN holds) and prints its
    // bounds as -20.000000.
    const std::string range = "[" + boundText(low) + ", " + boundText(high) + "]";
    return CLI::Validator(
        [=](std::string& text) {
            char* end = nullptr;
            const double value = std::strtod(text.c_str(), &end);
            if (text.empty() || *end != '\0' || !(value >= low && value <= high))
                return text + " is not " + what + " in " + range;
            return std::string();
        },
        "FLOAT in " + range);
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
