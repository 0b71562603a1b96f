// `umbra plan` (README "More than one machine"): the tasks of a job array, one line each, the
// arguments that the task adds to its `umbra render`: --region X,Y,W,H for a render split
// into regions of about equal cost, --time T for the frames of an animation, or both.
#include <charconv>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "base/errors.h"
#include "cli/commands.h"
#include "pack/pack.h"
#include "regions/plan.h"
#include "scene/scene_files.h"

namespace umbra::cli {

namespace {

struct PlanOptions {
    std::string scene;  // empty: the built-in default scene
    int tasks = 1;
    std::optional<int> frames;
    double fps = 24.0;
    SceneOverrides overrides;
    GltfFlags gltf;
    bool quiet = false;
    bool verbose = false;
};

// The shortest text that reads back as `value` (std::to_chars), so that --time T is the
// moment the plan means.
std::string numberText(double value) {
    char text[32];
    const auto [end, error] = std::to_chars(text, text + sizeof text, value);
    return error == std::errc() ? std::string(text, end) : std::to_string(value);
}

int runPlan(const PlanOptions& options) {
    GltfOptions gltf = options.gltf.options;
    if (options.frames) {
        const std::string extension =
            options.scene.empty() ? "" : lowercaseExtension(options.scene);
        if (extension != ".gltf" && extension != ".glb")
            throw InputError("--frames: the frames of an animation need a .gltf or .glb scene");
        if (!gltf.time) gltf.time = 0.0;  // the first frame
    } else if (gltf.animation && !gltf.time) {
        throw InputError("--animation needs --time or --frames");
    }
    if (options.frames && static_cast<long long>(*options.frames) * options.tasks > (1 << 20))
        throw InputError("--frames times --tasks is more than 2^20 tasks");
    Scene scene = loadSceneOrDefault(options.scene, options.quiet, gltf);
    options.overrides.applyTo(scene);
    const PackedScene packed = pack(scene);
    const long long pixels = static_cast<long long>(packed.width()) * packed.height();
    if (options.tasks > pixels) {
        throw InputError("--tasks " + std::to_string(options.tasks) + ": more tasks than the " +
                         std::to_string(packed.width()) + "x" + std::to_string(packed.height()) +
                         " image has pixels");
    }

    std::vector<std::string> regions;
    if (options.tasks > 1 || !options.frames) {
        const CostMap costs = estimateCost(packed);
        const std::vector<Region> planned =
            planRegions(costs, packed.width(), packed.height(), options.tasks);
        const std::vector<double> expected =
            regionCosts(costs, packed.width(), packed.height(), planned);
        const double total = std::accumulate(expected.begin(), expected.end(), 0.0);
        for (std::size_t i = 0; i < planned.size(); ++i) {
            regions.push_back("--region " + regionText(planned[i]));
            if (options.verbose && !options.quiet) {
                const double share = expected[i] / total;
                std::cerr << "umbra: task " << i << ": region " << regionText(planned[i]) << ", "
                          << numberText(std::round(share * 10000.0) / 100.0)
                          << "% of the expected cost\n";
            }
        }
    }
    if (!options.frames) {
        for (const std::string& region : regions) std::cout << region << '\n';
        return kExitOk;
    }
    for (int frame = 0; frame < *options.frames; ++frame) {
        const std::string time = "--time " + numberText(*gltf.time + frame / options.fps);
        if (regions.empty()) {
            std::cout << time << '\n';
            continue;
        }
        for (const std::string& region : regions) std::cout << time << ' ' << region << '\n';
    }
    return kExitOk;
}

}  // namespace

Command addPlanCommand(CLI::App& app) {
    auto options = std::make_shared<PlanOptions>();
    CLI::App* plan = app.add_subcommand(
        "plan", "print the tasks of a job array: one line of umbra render arguments each");
    plan->add_option("SCENE", options->scene,
                     std::string(kSceneHelp) + " (default: the built-in default scene)");
    plan->add_option("--tasks", options->tasks,
                     "split the image into N regions of about equal expected cost (default 1)")
        ->check(CLI::Range(1, 1 << 20));
    plan->add_option("--frames", options->frames,
                     "glTF animation: N frames from --time (default 0), one task each (times "
                     "--tasks regions each)")
        ->check(CLI::Range(1, 1 << 20));
    plan->add_option("--fps", options->fps, "frames per second of --frames (default 24)")
        ->check(numberIn(1e-3, 1e6, "a frame rate"));
    options->overrides.addTo(*plan);
    options->gltf.addTo(*plan, false);
    plan->add_flag("-q,--quiet", options->quiet, "print nothing but the plan and errors");
    plan->add_flag("-v,--verbose", options->verbose,
                   "also print each region's share of the expected cost on stderr");
    return [options] { return runPlan(*options); };
}

}  // namespace umbra::cli
