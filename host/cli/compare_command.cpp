// `umbra compare` (cli.md): both backends, the agreement figures of shading.md §6, and
// where the differences are.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "cli/commands.h"
#include "image/agreement.h"
#include "image/write.h"
#include "pack/pack.h"
#include "reference/raytrace.h"

namespace umbra::cli {

namespace {

struct CompareOptions {
    std::string scene;
    std::string report;
    bool json = false;
    AgreementBound bound;  // --max-over, --max-mad
    SceneOverrides overrides;
    GltfFlags gltf;
    GpuFlags gpu;
};

struct BackendImages {
    Image colour;
    Image primitive;
    Image shadow;
};

BackendImages renderAll(Backend& backend, const PackedScene& packed) {
    const auto with = [&](Aov aov) {
        RenderSettings settings;
        settings.aov = aov;
        return backend.render(packed, settings);
    };
    return {with(Aov::None), with(Aov::Primitive), with(Aov::Shadow)};
}

// Makes `folder` and the folders above it that are missing, one level at a time, and returns
// those that this process made, deepest first: only they may be removed again (another
// process may make, and write into, the same parent at the same time).
std::vector<std::filesystem::path> makeFolders(const std::filesystem::path& folder) {
    std::vector<std::filesystem::path> missing;  // folder, its parent, ..., deepest first
    std::error_code error;
    for (std::filesystem::path path = folder; !path.empty() && !std::filesystem::exists(path, error);
         path = path.parent_path()) {
        missing.push_back(path);
    }
    std::vector<std::filesystem::path> made;
    for (auto path = missing.rbegin(); path != missing.rend(); ++path) {
        if (std::filesystem::create_directory(*path, error)) {
            made.insert(made.begin(), *path);
        } else if (error) {
            for (const std::filesystem::path& level : made) std::filesystem::remove(level, error);
            throw InputError("--report " + folder.string() + ": " + error.message());
        }
    }
    return made;
}

// The report's files, written; a failure removes those written before it and the folders
// made for them (cli.md: no partial output).
std::vector<std::filesystem::path> writeReport(const std::filesystem::path& folder,
                                               const BackendImages& gpu, const BackendImages& cpu,
                                               Encoding encoding) {
    const Image images[] = {gpu.colour, cpu.colour, differenceHeatMap(gpu.colour, cpu.colour)};
    const Encoding encodings[] = {encoding, encoding, Encoding::Linear};
    const std::vector<std::filesystem::path> files = {folder / "gpu.png", folder / "cpu.png",
                                                      folder / "diff.png"};
    const std::vector<std::filesystem::path> made = makeFolders(folder);
    for (std::size_t i = 0; i < files.size(); ++i) {
        try {
            writeImage(images[i], files[i], encodings[i]);
        } catch (...) {  // a file that cannot be written, or an interruption
            std::error_code error;
            for (std::size_t j = 0; j < i; ++j) std::filesystem::remove(files[j], error);
            // Only while empty: remove() leaves a folder that something else wrote into.
            for (const std::filesystem::path& path : made) std::filesystem::remove(path, error);
            throw;
        }
    }
    return files;
}

void printJson(const CompareOptions& options, const Scene& scene, const std::string& device,
               const Agreement& agreement, const DifferenceCauses& causes,
               const std::vector<std::filesystem::path>& report) {
    nlohmann::json files = nlohmann::json::array();
    for (const std::filesystem::path& file : report) files.push_back(file.string());
    const nlohmann::json out = {
        {"scene", options.scene.empty() ? nlohmann::json() : nlohmann::json(options.scene)},
        {"width", scene.camera.width},
        {"height", scene.camera.height},
        {"samples", scene.samples},
        {"gpu", device},
        {"cpu", "reference"},
        {"pixels", agreement.pixels},
        {"pixelsOverTwo", agreement.pixelsOverTwo},
        {"shareOverTwo", agreement.shareOverTwo},
        {"largestDifference", agreement.largestDifference},
        {"pixelsWithinTwo", agreement.pixels - agreement.pixelsOverTwo},
        {"meanAbsoluteDifference", agreement.meanAbsoluteDifferenceOfOthers},
        // JSON has no infinity: null for identical images.
        {"psnr", std::isinf(agreement.psnr) ? nlohmann::json() : nlohmann::json(agreement.psnr)},
        {"bound",
         {{"levels", kAgreementLevels},
          {"maxOver", options.bound.maxShareOver},
          {"maxMad", options.bound.meanBelow}}},
        {"differences",
         {{"primitive", causes.primitive},
          {"shadow", causes.shadow},
          {"rounding", causes.rounding}}},
        {"agree", agreement.agree},
        {"report", files},
    };
    std::cout << out.dump(2) << '\n';
}

void printText(const std::string& device, const AgreementBound& bound, const Agreement& agreement,
               const DifferenceCauses& causes, const std::vector<std::filesystem::path>& report) {
    // shading.md §6: the mean leaves out the pixels over 2 levels, which the share counts.
    const std::size_t pixelsWithinTwo = agreement.pixels - agreement.pixelsOverTwo;
    std::cout << std::fixed << std::setprecision(4) << "gpu: " << device << "\ncpu: reference\n"
              << "pixels over " << kAgreementLevels << " levels: " << agreement.pixelsOverTwo
              << " of " << agreement.pixels << " (" << 100.0 * agreement.shareOverTwo
              << "%, at most " << 100.0 * bound.maxShareOver << "%)\n"
              << "largest difference: " << agreement.largestDifference << " levels\n"
              << "mean absolute difference over all channels of the " << pixelsWithinTwo
              << " pixels within " << kAgreementLevels
              << " levels: " << agreement.meanAbsoluteDifferenceOfOthers << " levels (below "
              << bound.meanBelow << ")\n"
              << "PSNR: "
              << (std::isinf(agreement.psnr) ? std::string("inf") : std::to_string(agreement.psnr))
              << " dB\n"
              << "pixels that differ: " << causes.primitive << " see another primitive, "
              << causes.shadow << " another shadow, " << causes.rounding << " rounding only\n"
              << (agreement.agree ? "agree" : "DISAGREE") << "\n";
    if (!report.empty()) {
        std::cout << "report: " << report.front().string() << ", cpu.png, diff.png\n";
    }
}

int runCompare(const CompareOptions& options) {
    if (!options.report.empty()) checkOutputFolder(options.report);
    Scene scene = loadSceneOrDefault(options.scene, false, options.gltf.options);
    options.overrides.applyTo(scene);
    const PackedScene packed = pack(scene);

    const std::unique_ptr<Backend> gpuBackend = makeBackend("gpu", options.gpu);
    const std::unique_ptr<Backend> cpuBackend = std::make_unique<ReferenceRenderer>();
    const BackendImages gpu = renderAll(*gpuBackend, packed);
    const BackendImages cpu = renderAll(*cpuBackend, packed);

    const Agreement agreement = compareImages(gpu.colour, cpu.colour, options.bound);
    const DifferenceCauses causes = classifyDifferences(gpu.colour, cpu.colour, gpu.primitive,
                                                        cpu.primitive, gpu.shadow, cpu.shadow);
    const std::vector<std::filesystem::path> report =
        options.report.empty() ? std::vector<std::filesystem::path>{}
                               : writeReport(options.report, gpu, cpu, scene.encoding);
    if (options.json) {
        printJson(options, scene, gpuBackend->device(), agreement, causes, report);
    } else {
        printText(gpuBackend->device(), options.bound, agreement, causes, report);
    }
    return agreement.agree ? kExitOk : kExitDisagree;
}

}  // namespace

Command addCompareCommand(CLI::App& app) {
    auto options = std::make_shared<CompareOptions>();
    CLI::App* compare = app.add_subcommand(
        "compare", "render a scene on both backends and print how well they agree");
    compare->add_option("SCENE", options->scene,
                        std::string(kSceneHelp) + " (default: the built-in default scene)");
    compare->add_option("--report", options->report,
                        "write gpu.png, cpu.png and diff.png into DIR (made if missing)")
        ->type_name("DIR");
    compare->add_flag("--json", options->json, "print one JSON object instead of the text");
    compare
        ->add_option("--max-over", options->bound.maxShareOver,
                     "agree with at most this fraction of the pixels over 2 levels (shading.md "
                     "§6: 0.001)")
        ->check(numberIn(0.0, 1.0, "a fraction"));
    compare
        ->add_option("--max-mad", options->bound.meanBelow,
                     "agree with a mean absolute difference of the other pixels below this many "
                     "levels (shading.md §6: 0.05)")
        ->check(numberIn(0.0, 255.0, "a number of levels"));
    options->overrides.addTo(*compare);
    options->gltf.addTo(*compare);
    options->gpu.addTo(*compare);
    return [options] { return runCompare(*options); };
}

}  // namespace umbra::cli
