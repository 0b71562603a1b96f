// `umbra render` (cli.md): load, override, pack, render on a backend, write.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "base/errors.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "image/write.h"
#include "pack/pack.h"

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
    GpuFlags gpu;
    unsigned threads = 0;
    bool quiet = false;
    bool verbose = false;
};

const std::map<std::string, Aov> kAovNames = {
    {"depth", Aov::Depth},
    {"normal", Aov::Normal},
    {"primitive", Aov::Primitive},
    {"shadow", Aov::Shadow},
};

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
    if (!isImageExtension(output)) {
        throw InputError("-o " + output.string() + ": unknown image format \"" +
                         output.extension().string() + "\" (use .png, .ppm or .pfm)");
    }
    checkOutputFile(output);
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
                  << bvh.sahCost << ", built in " << bvh.buildSeconds << " s" << std::endl;
    }

    RenderSettings settings;
    settings.aov = options.aov ? kAovNames.at(*options.aov) : Aov::None;

    Image image;
    std::string backend;
    {
        ProgressLine progress("umbra: rendering", options.quiet);
        settings.progress = progress.callback();
        const std::unique_ptr<Backend> renderer =
            makeBackend(options.backend, options.gpu, options.threads);
        RenderStats stats;
        image = renderer->render(packed, settings, &stats);
        backend = renderer->device();
        if (stats.shader.clock == Clock::Device) {
            backend += ", shader " + secondsText(stats.shader.seconds) + " (" +
                       clockName(stats.shader.clock) + ")";
        }
    }
    writeImage(image, output, scene.encoding);
    const std::chrono::duration<double> seconds = std::chrono::steady_clock::now() - start;
    if (!options.quiet) {
        std::cout << "wrote " << output.string() << " (" << image.width << "x" << image.height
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
    options->gpu.addTo(*render);
    render->add_option("--threads", options->threads, "CPU reference threads (default: every core)")
        ->check(CLI::Range(0u, 1024u));
    render->add_flag("-q,--quiet", options->quiet, "print nothing but errors");
    render->add_flag("-v,--verbose", options->verbose,
                     "also print the BVH's size, depth, SAH cost and build time");
    return [render, options] { return runRender(*render, *options); };
}

}  // namespace umbra::cli
