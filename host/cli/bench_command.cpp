// `umbra bench` (cli.md): times a scene's frames on one backend, optionally several shader
// variants interleaved frame by frame, and reports medians and rays per second.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/progress.h"
#include "errors.h"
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

// One frame's figures, in seconds; the GPU parts are 0 on the CPU backend.
struct Frame {
    double whole = 0.0;
    double upload = 0.0;
    double shader = 0.0;
    double readback = 0.0;
    std::uint64_t rays = 0;
};

struct Spread {
    double median = 0.0;
    double min = 0.0;
    double max = 0.0;
};

template <typename T>
Spread spreadOf(std::vector<T> values) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    // The mean of the two middle values for an even count.
    const double median = n % 2 == 1 ? double(values[n / 2])
                                     : 0.5 * (double(values[n / 2 - 1]) + double(values[n / 2]));
    return {median, double(values.front()), double(values.back())};
}

template <typename Field>
Spread spreadOf(const std::vector<Frame>& frames, Field field) {
    std::vector<double> values;
    for (const Frame& frame : frames) values.push_back(double(frame.*field));
    return spreadOf(values);
}

std::string trim(const std::string& text) {
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string::npos) return "";
    return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// `--variant "NAME: FLAGS"`: FLAGS are --define, --workgroup and --shader-dir, from their
// defaults (not from the baseline's), so that a variant reads as exactly what it runs.
Variant parseVariant(const std::string& text, std::optional<int> device) {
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
    variant.flags.device = device;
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
        Variant variant = parseVariant(text, options.gpu.device);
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

double ms(double seconds) {
    return seconds * 1e3;
}

nlohmann::json msJson(const Spread& spread) {
    return {{"median", ms(spread.median)}, {"min", ms(spread.min)}, {"max", ms(spread.max)}};
}

// The figures of one variant (or of the CPU backend) over its counted frames.
struct Result {
    std::string name;
    std::string flags;  // empty on the CPU backend
    std::vector<std::string> defines;
    std::string workgroup;
    std::string shaderDir;
    std::vector<Frame> frames;

    Spread whole() const { return spreadOf(frames, &Frame::whole); }
    Spread upload() const { return spreadOf(frames, &Frame::upload); }
    Spread shader() const { return spreadOf(frames, &Frame::shader); }
    Spread readback() const { return spreadOf(frames, &Frame::readback); }
    std::uint64_t rays() const { return std::uint64_t(spreadOf(frames, &Frame::rays).median); }
};

// The time that rays/s and the ratios are taken over: what a shader experiment changes
// (the shader's own time) on the GPU, the whole frame on the CPU.
double keyTime(const Result& result, bool gpu) {
    return gpu ? result.shader().median : result.whole().median;
}

double mraysPerSecond(const Result& result, bool gpu) {
    const double seconds = keyTime(result, gpu);
    return seconds > 0.0 ? double(result.rays()) / seconds / 1e6 : 0.0;
}

struct Report {
    std::string scene;
    std::string backend;
    std::string device;
    std::string driver;
    const Scene* sceneData = nullptr;
    const PackedScene* packed = nullptr;
    int frames = 0;
    int warmup = 0;
    unsigned threads = 0;
    std::vector<Result> results;
};

void printJson(const Report& report) {
    const bool gpu = report.backend == "gpu";
    const Scene& scene = *report.sceneData;
    const BvhStats& bvh = report.packed->bvhStats;
    nlohmann::json variants = nlohmann::json::array();
    const double baseline = keyTime(report.results.front(), gpu);
    for (const Result& result : report.results) {
        nlohmann::json entry = {{"name", result.name},
                                {"frameMs", msJson(result.whole())},
                                {"rays", result.rays()},
                                {"mraysPerSecond", mraysPerSecond(result, gpu)},
                                {"ratio", baseline > 0.0 ? keyTime(result, gpu) / baseline : 0.0}};
        if (gpu) {
            entry["defines"] = result.defines;
            entry["workgroup"] = result.workgroup;
            entry["shaderDir"] = result.shaderDir;
            entry["uploadMs"] = msJson(result.upload());
            entry["shaderMs"] = msJson(result.shader());
            entry["readbackMs"] = msJson(result.readback());
        }
        variants.push_back(entry);
    }
    nlohmann::json out = {
        {"scene", report.scene},
        {"backend", report.backend},
        {"device", report.device},
        {"driver", report.driver},
        {"width", scene.camera.width},
        {"height", scene.camera.height},
        {"samples", scene.samples},
        {"frames", report.frames},
        {"warmup", report.warmup},
        {"primitives",
         {{"spheres", scene.spheres.size()},
          {"planes", scene.planes.size()},
          {"triangles", scene.triangles.size()},
          {"lights", scene.lights.size()}}},
        {"bvh",
         {{"buildMs", ms(bvh.buildSeconds)},
          {"nodes", bvh.nodes},
          {"depth", bvh.depth},
          {"sahCost", bvh.sahCost}}},
        {"variants", variants},
    };
    if (!gpu) out["threads"] = report.threads;
    std::cout << out.dump(2) << '\n';
}

std::string count(std::size_t n, const std::string& thing) {
    return std::to_string(n) + " " + thing + (n == 1 ? "" : "s");
}

void printTable(const Report& report) {
    const bool gpu = report.backend == "gpu";
    const Scene& scene = *report.sceneData;
    const BvhStats& bvh = report.packed->bvhStats;
    std::printf("scene: %s, %dx%d, %s, %s, %s, %s, %s\n", report.scene.c_str(), scene.camera.width,
                scene.camera.height, count(scene.samples, "sample").c_str(),
                count(scene.spheres.size(), "sphere").c_str(),
                count(scene.planes.size(), "plane").c_str(),
                count(scene.triangles.size(), "triangle").c_str(),
                count(scene.lights.size(), "light").c_str());
    std::printf("bvh: %d nodes, depth %d, SAH cost %.4g, built in %.1f ms\n", bvh.nodes, bvh.depth,
                bvh.sahCost, ms(bvh.buildSeconds));
    if (gpu) {
        std::printf("device: %s, driver %s\n", report.device.c_str(), report.driver.c_str());
    } else {
        std::printf("device: %s\n", report.device.c_str());
    }
    std::printf("frames: %d per variant after %d warm-up%s; medians in ms\n", report.frames,
                report.warmup, report.results.size() > 1 ? ", interleaved frame by frame" : "");
    const double baseline = keyTime(report.results.front(), gpu);
    if (gpu) {
        std::printf("%-12s %10s %9s %10s %10s %12s %9s %7s  %s\n", "variant", "frame", "upload",
                    "shader", "read-back", "rays/frame", "Mrays/s", "ratio", "flags");
    } else {
        std::printf("%-12s %10s %12s %9s\n", "variant", "frame", "rays/frame", "Mrays/s");
    }
    for (const Result& result : report.results) {
        const double ratio = baseline > 0.0 ? keyTime(result, gpu) / baseline : 0.0;
        if (gpu) {
            std::printf("%-12s %10.2f %9.2f %10.2f %10.2f %12llu %9.2f %7.3f  %s\n",
                        result.name.c_str(), ms(result.whole().median), ms(result.upload().median),
                        ms(result.shader().median), ms(result.readback().median),
                        static_cast<unsigned long long>(result.rays()), mraysPerSecond(result, gpu),
                        ratio, result.flags.c_str());
        } else {
            std::printf("%-12s %10.2f %12llu %9.2f\n", result.name.c_str(),
                        ms(result.whole().median), static_cast<unsigned long long>(result.rays()),
                        mraysPerSecond(result, gpu));
        }
    }
    if (gpu) {
        std::printf(
            "Mrays/s: rays over the shader time; ratio: shader time over the "
            "baseline's\n");
    }
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int runBench(const BenchOptions& options) {
    const bool gpu = options.backend == "gpu";
    if (!gpu && !options.variants.empty()) {
        throw InputError("--variant: variants are shader variants, for --backend gpu only");
    }
    // Flags are checked before the scene is loaded and packed, which may take seconds.
    const std::vector<Variant> variants = gpu ? variantsOf(options) : std::vector<Variant>{};

    Scene scene = loadSceneOrDefault(options.scene, options.quiet);
    options.overrides.applyTo(scene);
    const PackedScene packed = pack(scene);

    Report report;
    report.scene = options.scene;
    report.backend = options.backend;
    report.sceneData = &scene;
    report.packed = &packed;
    report.frames = options.frames;
    report.warmup = options.warmup;

    const int rounds = options.warmup + options.frames;
    ProgressLine progress("umbra: bench", options.quiet);
    const auto show = progress.callback();
    if (gpu) {
        // Each variant its own pipeline on the same device; all render the same PackedScene.
        std::vector<std::unique_ptr<VulkanRenderer>> renderers;
        for (const Variant& variant : variants) {
            renderers.push_back(std::make_unique<VulkanRenderer>(variant.options));
            Result result;
            result.name = variant.name;
            result.flags = describe(variant.flags);
            result.defines = variant.flags.defines;
            result.workgroup = variant.flags.workgroup;
            result.shaderDir = variant.flags.shaderDir;
            report.results.push_back(std::move(result));
        }
        report.device = renderers.front()->device().name;
        report.driver = renderers.front()->device().driver;
        // A B A B ...: drift of the machine's speed hits every variant alike.
        for (int round = 0; round < rounds; ++round) {
            for (std::size_t v = 0; v < renderers.size(); ++v) {
                VulkanRenderer& renderer = *renderers[v];
                const auto start = std::chrono::steady_clock::now();
                renderer.render(packed, {});
                Frame frame;
                frame.whole = secondsSince(start);
                frame.upload = renderer.lastTimings().upload;
                frame.shader = renderer.lastTimings().shader;
                frame.readback = renderer.lastTimings().readback;
                frame.rays = renderer.lastRaysCast();
                if (round >= options.warmup) report.results[v].frames.push_back(frame);
                if (show)
                    show(double(round * renderers.size() + v + 1) / (rounds * renderers.size()));
            }
        }
    } else {
        RenderSettings settings;
        settings.threads = options.threads;
        report.threads = options.threads != 0 ? options.threads
                                              : std::max(1u, std::thread::hardware_concurrency());
        report.device = "cpu reference, " + std::to_string(report.threads) +
                        (report.threads == 1 ? " thread" : " threads");
        Result result;
        result.name = "cpu";
        for (int round = 0; round < rounds; ++round) {
            const auto start = std::chrono::steady_clock::now();
            Frame frame;
            renderReference(packed, settings, &frame.rays);
            frame.whole = secondsSince(start);
            if (round >= options.warmup) result.frames.push_back(frame);
            if (show) show(double(round + 1) / rounds);
        }
        report.results.push_back(std::move(result));
    }

    if (options.json) {
        printJson(report);
    } else {
        printTable(report);
    }
    return kExitOk;
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
    auto options = std::make_shared<BenchOptions>();
    CLI::App* bench = app.add_subcommand(
        "bench", "time a scene's frames: medians of upload, shader, read-back, rays per second");
    bench->add_option("SCENE", options->scene, "a .json scene, or a .gltf / .glb / .obj model")
        ->required();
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
    options->gpu.addTo(*bench);
    bench->add_option("--variant", options->variants,
                      "\"NAME: FLAGS\": another shader variant, run interleaved with the "
                      "baseline (the plain flags); FLAGS are --define, --workgroup, "
                      "--shader-dir (repeatable)");
    bench->add_option("--threads", options->threads, "CPU reference threads (default: every core)")
        ->check(CLI::Range(0u, 1024u));
    bench->add_flag("--json", options->json, "print one JSON object instead of the table");
    bench->add_flag("-q,--quiet", options->quiet, "no progress line, no loader warnings");
    return [options] { return runBench(*options); };
}

}  // namespace umbra::cli
