// `umbra render` (cli.md): load, override, pack, render on a backend, write.
#include <charconv>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "base/errors.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "image/write.h"
#include "pack/pack.h"
#include "regions/part.h"
#include "scene/scene_files.h"

namespace umbra::cli {

namespace {

struct RenderOptions {
    std::string scene;  // empty: the built-in default scene
    std::string output;
    std::string backend = "gpu";
    SceneOverrides overrides;
    GltfFlags gltf;
    std::optional<std::string> encoding;
    std::optional<std::string> aov;
    std::optional<std::string> region;  // X,Y,W,H
    GpuFlags gpu;
    unsigned threads = 0;
    bool quiet = false;
    bool verbose = false;
};

// --region X,Y,W,H: four integers, the size positive; whether it lies inside the image is
// checked once the image's size is known (regionOf).
Region parseRegion(const std::string& text) {
    Region region;
    int* fields[] = {&region.x, &region.y, &region.width, &region.height};
    const char* at = text.data();
    const char* end = text.data() + text.size();
    for (std::size_t i = 0; i < std::size(fields); ++i) {
        const auto [next, error] = std::from_chars(at, end, *fields[i]);
        const bool last = i + 1 == std::size(fields);
        const bool separated = last ? next == end : next != end && *next == ',';
        if (error != std::errc() || next == at || !separated) {
            throw InputError("--region " + text + ": expected X,Y,W,H (four integers)");
        }
        at = next + 1;
    }
    if (region.x < 0 || region.y < 0 || region.width <= 0 || region.height <= 0)
        throw InputError("--region " + text + ": X and Y must be >= 0, W and H > 0");
    return region;
}

// PartInfo::render's shader variant: the GPU flags that change the shader, in order.
std::string shaderVariant(const std::string& backend, const GpuFlags& gpu) {
    if (backend != "gpu") return "";
    std::string variant = gpu.shaderDir.empty() ? "" : "--shader-dir " + gpu.shaderDir;
    for (const std::string& define : gpu.defines) variant += " --define " + define;
    return variant;
}

std::filesystem::path outputPath(const RenderOptions& options) {
    if (!options.output.empty()) return options.output;
    // cli.md: the scene's base name with .png, in the current folder.
    const std::string stem =
        options.scene.empty() ? "default" : std::filesystem::path(options.scene).stem().string();
    return stem + ".png";
}

int runRender(const CLI::App& command, const RenderOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const std::filesystem::path output = outputPath(options);
    // A folder first: its name has no extension, but "unknown image format" would mislead.
    checkOutputFile(output);
    if (!isImageExtension(output)) {
        throw InputError("-o " + output.string() + ": unknown image format \"" +
                         output.extension().string() + "\" (use .png, .ppm or .pfm)");
    }
    const std::optional<Region> region =
        options.region ? std::optional(parseRegion(*options.region)) : std::nullopt;
    if (region && options.aov == "depth" && isEightBitExtension(output)) {
        // toEightBit scales depth by the image's largest t, which a region does not know.
        throw InputError(
            "--region with --aov depth needs a .pfm output: 8-bit depth is scaled by the whole "
            "image's largest t (assemble PFM parts into the 8-bit image)");
    }
    if (region && lowercaseExtension(output) == ".png" &&
        static_cast<std::uint64_t>(region->width) * region->height > kMaxPngPartPixels) {
        throw InputError("--region " + *options.region + ": a PNG part holds at most 2^26 "
                         "pixels, what umbra assemble reads back (use .ppm or .pfm)");
    }
    if (region) checkOutputFile(sidecarPath(output));
    warnUnusedFlags(command, options.backend, options.quiet);
    Scene scene = loadSceneOrDefault(options.scene, options.quiet, options.gltf.options);
    options.overrides.applyTo(scene);
    if (options.encoding) {
        scene.encoding = *options.encoding == "srgb" ? Encoding::Srgb : Encoding::Linear;
    }
    const PackedScene packed = pack(scene);
    if (options.verbose && !options.quiet) {
        const BvhStats& bvh = packed.bvhStats;
        std::cout << "bvh: " << scene.spheres.size() + scene.triangles.size() << " primitives, "
                  << bvh.nodes << " nodes (" << bvh.leaves << " leaves, largest " << bvh.largestLeaf
                  << "), depth " << bvh.depth << ", stack need " << bvh.stackNeed << ", SAH cost "
                  << bvh.sahCost << ", built in " << millisecondsText(bvh.buildSeconds)
                  << std::endl;
    }

    RenderSettings settings;
    settings.aov = options.aov ? *aovNamed(*options.aov) : Aov::None;  // CLI11 checked the name
    settings.region = region;
    const Region pixels = regionOf(packed, settings);  // a region outside the image: exit 2 now

    Image image;
    std::string backend;
    std::string device;
    {
        ProgressLine progress("umbra: rendering", options.quiet);
        settings.progress = progress.callback();
        const std::unique_ptr<Backend> renderer =
            makeBackend(options.backend, options.gpu, options.threads);
        RenderStats stats;
        image = renderer->render(packed, settings, &stats);
        device = renderer->device();
        backend = device;
        if (stats.shader.clock == Clock::Device) {
            backend += ", shader " + secondsText(stats.shader.seconds) + " (" +
                       clockName(stats.shader.clock) + ")";
        }
    }
    if (region) {
        PartInfo part;
        part.render = renderFingerprint(packed, settings.aov, scene.encoding,
                                        shaderVariant(options.backend, options.gpu));
        part.width = packed.width();
        part.height = packed.height();
        part.region = pixels;
        part.aov = settings.aov;
        part.encoding = scene.encoding;
        part.scene = options.scene.empty() ? "the built-in default scene" : options.scene;
        part.backend = options.backend;
        part.device = device;
        part.umbraVersion = UMBRA_VERSION;
        writePart(image, output, part);
    } else {
        writeImage(image, output, scene.encoding);
    }
    const std::chrono::duration<double> seconds = std::chrono::steady_clock::now() - start;
    if (!options.quiet) {
        std::cout << "wrote " << output.string() << " (" << image.width << "x" << image.height
                  << (region ? " region " + regionText(pixels) + " of " +
                                   std::to_string(packed.width()) + "x" +
                                   std::to_string(packed.height())
                             : std::string())
                  << ", " << scene.samples << (scene.samples == 1 ? " sample" : " samples") << ", "
                  << backend << ", total " << secondsText(seconds.count()) << ")\n";
    }
    return kExitOk;
}

}  // namespace

Command addRenderCommand(CLI::App& app) {
    auto options = std::make_shared<RenderOptions>();
    CLI::App* render = app.add_subcommand("render", "render a scene to an image");
    render->add_option("SCENE", options->scene,
                       std::string(kSceneHelp) + " (default: the built-in default scene)");
    render->add_option("-o,--output", options->output,
                       "output image: .png, .ppm or .pfm (default: SCENE's name with .png)");
    render
        ->add_option("--backend", options->backend,
                     "gpu (the Vulkan compute shader) or cpu (the CPU reference)")
        ->check(CLI::IsMember({"gpu", "cpu"}))
        ->capture_default_str();
    options->overrides.addTo(*render);
    options->gltf.addTo(*render);
    render->add_option("--encoding", options->encoding, "8-bit encoding: linear or srgb")
        ->check(CLI::IsMember({"linear", "srgb"}));
    render
        ->add_option("--aov", options->aov,
                     "write a debug output instead: depth, normal, primitive or shadow")
        ->check(CLI::IsMember({"depth", "normal", "primitive", "shadow"}));
    render->add_option("--region", options->region,
                       "X,Y,W,H: render only that rectangle of the full image (row 0 at the top), "
                       "with a sidecar OUT.json for umbra assemble");
    options->gpu.addTo(*render);
    render->add_option("--threads", options->threads, "CPU reference threads (default: every core)")
        ->check(CLI::Range(0u, 1024u));
    render->add_flag("-q,--quiet", options->quiet, "print nothing but errors");
    render->add_flag("-v,--verbose", options->verbose,
                     "also print the BVH's size, depth, SAH cost and build time");
    return [render, options] { return runRender(*render, *options); };
}

}  // namespace umbra::cli
