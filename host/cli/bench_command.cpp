// `umbra bench` (cli.md): times a scene's frames on one backend, optionally several shader
// variants interleaved frame by frame, and reports medians and rays per second.
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "base/errors.h"
#include "cli/bench_report.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "pack/pack.h"
#include "reference/raytrace.h"

namespace umbra::cli {

namespace {

struct BenchOptions {
    std::string scene;
    std::string backend = "gpu";
    int frames = 10;
    int warmup = 2;
    SceneOverrides overrides;
    GltfFlags gltf;
    GpuFlags gpu;                       // the baseline variant, and the device of all
    std::vector<std::string> variants;  // "NAME: FLAGS", each
    unsigned threads = 0;
    bool json = false;
    bool quiet = false;
};

// One shader variant: the flags that made it, and the options they give.
struct Variant {
    std::string name;
    GpuFlags flags;
    GpuOptions options;
};

std::string trim(const std::string& text) {
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string::npos) return "";
    return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// `--variant "NAME: FLAGS"`: FLAGS are --define, --workgroup and --shader-dir, from their
// defaults (not from the baseline's), so that a variant reads as exactly what it runs.
Variant parseVariant(const std::string& text, const GpuFlags& baseline) {
    const std::size_t colon = text.find(':');
    const std::string name = colon == std::string::npos ? "" : trim(text.substr(0, colon));
    if (name.empty() || name.find_first_of(" \t") != std::string::npos) {
        throw InputError("--variant \"" + text +
                         "\": expected \"NAME: FLAGS\", e.g. \"wide: --workgroup 16x8\"");
    }
    Variant variant;
    variant.name = name;
    CLI::App flags("a shader variant", "--variant " + name);
    variant.flags.addTo(flags);
    try {
        flags.parse(text.substr(colon + 1), false);
    } catch (const CLI::Error& error) {  // a parse error, or --help
        throw InputError("--variant " + name + ": " +
                         (error.get_exit_code() == 0 ? "--help is not a variant flag"
                                                     : std::string(error.what())));
    }
    if (variant.flags.device) {
        throw InputError("--variant " + name +
                         ": --device is not a variant flag (every variant runs on the same "
                         "device; give --device once)");
    }
    if (variant.flags.noCache) {
        throw InputError("--variant " + name +
                         ": --no-cache is not a variant flag (it is for every variant; give "
                         "--no-cache once)");
    }
    variant.flags.device = baseline.device;
    variant.flags.noCache = baseline.noCache;
    try {
        variant.options = variant.flags.options();
    } catch (const InputError& error) {
        throw InputError("--variant " + name + ": " + error.what());
    }
    return variant;
}

std::vector<Variant> variantsOf(const BenchOptions& options) {
    std::vector<Variant> variants;
    variants.push_back({"baseline", options.gpu, options.gpu.options()});
    std::set<std::string> names = {"baseline"};
    for (const std::string& text : options.variants) {
        Variant variant = parseVariant(text, options.gpu);
        if (!names.insert(variant.name).second) {
            throw InputError("--variant " + variant.name +
                             ": the name is used twice (the plain flags are \"baseline\")");
        }
        variants.push_back(std::move(variant));
    }
    return variants;
}

// What the variant's flags say, for the report: "--define X=1 --workgroup 16x8".
std::string describe(const GpuFlags& flags) {
    std::string text;
    if (!flags.shaderDir.empty()) text += "--shader-dir " + flags.shaderDir + " ";
    for (const std::string& define : flags.defines) text += "--define " + define + " ";
    return text + "--workgroup " + flags.workgroup;
}

int runBench(const CLI::App& command, const BenchOptions& options) {
    const bool gpu = options.backend == "gpu";
    if (!gpu && !options.variants.empty()) {
        throw InputError("--variant: variants are shader variants, for --backend gpu only");
    }
    // Flags are checked before the scene is loaded and packed, which may take seconds.
    const std::vector<Variant> variants = gpu ? variantsOf(options) : std::vector<Variant>{};
    warnUnusedFlags(command, options.backend, options.quiet);

    Scene scene = loadSceneOrDefault(options.scene, options.quiet, options.gltf.options);
    options.overrides.applyTo(scene);
    const PackedScene packed = pack(scene);

    BenchReport report;
    report.scene = options.scene;
    report.backend = options.backend;
    report.sceneData = &scene;
    report.packed = &packed;
    report.frames = options.frames;
    report.warmup = options.warmup;

    // One backend per variant, each its own pipeline on the same device; on the CPU, the
    // reference alone. All render the same PackedScene.
    std::vector<std::unique_ptr<Backend>> backends;
    if (gpu) {
        for (const Variant& variant : variants) {
            backends.push_back(std::make_unique<VulkanRenderer>(variant.options));
            report.results.push_back({variant.name,
                                      describe(variant.flags),
                                      variant.flags.defines,
                                      variant.flags.workgroup,
                                      variant.flags.shaderDir,
                                      {}});
        }
    } else {
        auto reference = std::make_unique<ReferenceRenderer>(options.threads);
        report.threads = reference->threads();
        backends.push_back(std::move(reference));
        report.results.push_back({"cpu", "", {}, "", "", {}});
    }
    report.device = backends.front()->device();
    report.driver = backends.front()->driver();

    // A B A B ...: drift of the machine's speed hits every variant alike.
    const int rounds = options.warmup + options.frames;
    ProgressLine progress("umbra: bench", options.quiet);
    const auto show = progress.callback();
    // Every frame renders the same packed scene: the GPU uploads it once, in the first.
    RenderSettings settings;
    settings.keepScene = true;
    for (int round = 0; round < rounds; ++round) {
        for (std::size_t v = 0; v < backends.size(); ++v) {
            RenderStats stats;
            backends[v]->render(packed, settings, &stats);
            if (round >= options.warmup) report.results[v].frames.push_back(stats);
            if (show) show(double(round * backends.size() + v + 1) / (rounds * backends.size()));
        }
    }

    if (options.json) {
        printBenchJson(report);
    } else {
        printBenchTable(report);
    }
    return kExitOk;
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
    auto options = std::make_shared<BenchOptions>();
    CLI::App* bench = app.add_subcommand(
        "bench", "time a scene's frames: medians of upload, shader, read-back, rays per second");
    bench->add_option("SCENE", options->scene, kSceneHelp)->required();
    bench
        ->add_option("--backend", options->backend,
                     "gpu (the Vulkan compute shader) or cpu (the CPU reference)")
        ->check(CLI::IsMember({"gpu", "cpu"}))
        ->capture_default_str();
    bench->add_option("--frames", options->frames, "frames counted per variant (the median)")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    bench->add_option("--warmup", options->warmup, "frames rendered first and not counted")
        ->check(CLI::Range(0, 100000))
        ->capture_default_str();
    options->overrides.addTo(*bench);
    options->gltf.addTo(*bench);
    options->gpu.addTo(*bench);
    bench->add_option("--variant", options->variants,
                      "\"NAME: FLAGS\": another shader variant, run interleaved with the "
                      "baseline (the plain flags); FLAGS are --define, --workgroup, "
                      "--shader-dir (repeatable)");
    bench->add_option("--threads", options->threads, "CPU reference threads (default: every core)")
        ->check(CLI::Range(0u, 1024u));
    bench->add_flag("--json", options->json, "print one JSON object instead of the table");
    bench->add_flag("-q,--quiet", options->quiet, "no progress line, no loader warnings");
    return [bench, options] { return runBench(*bench, *options); };
}

}  // namespace umbra::cli
