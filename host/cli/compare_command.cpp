// `umbra compare` (cli.md): both backends, the agreement figures of shading.md §6, and
// where the differences are.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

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

int runCompare(const CompareOptions& options) {
    Scene scene = loadSceneOrDefault(options.scene, false, options.gltf.options);
    options.overrides.applyTo(scene);
    const PackedScene packed = pack(scene);

    const std::unique_ptr<Backend> gpuBackend = makeBackend("gpu", options.gpu);
    const std::unique_ptr<Backend> cpuBackend = std::make_unique<ReferenceRenderer>();
    const BackendImages gpu = renderAll(*gpuBackend, packed);
    const BackendImages cpu = renderAll(*cpuBackend, packed);

    const Agreement agreement = compareImages(gpu.colour, cpu.colour);
    const DifferenceCauses causes = classifyDifferences(gpu.colour, cpu.colour, gpu.primitive,
                                                        cpu.primitive, gpu.shadow, cpu.shadow);
    // shading.md §6: the mean leaves out the pixels over 2 levels, which the share counts.
    const std::size_t pixelsWithinTwo = agreement.pixels - agreement.pixelsOverTwo;
    std::cout << std::fixed << std::setprecision(4) << "gpu: " << gpuBackend->device()
              << "\ncpu: reference\n"
              << "pixels over " << kAgreementLevels << " levels: " << agreement.pixelsOverTwo
              << " of " << agreement.pixels << " (" << 100.0 * agreement.shareOverTwo
              << "%, at most " << kAgreementSharePercent << "%)\n"
              << "largest difference: " << agreement.largestDifference << " levels\n"
              << "mean absolute difference over all channels of the " << pixelsWithinTwo
              << " pixels within " << kAgreementLevels
              << " levels: " << agreement.meanAbsoluteDifferenceOfOthers << " levels (below "
              << kAgreementMeanLevels << ")\n"
              << "PSNR: "
              << (std::isinf(agreement.psnr) ? std::string("inf") : std::to_string(agreement.psnr))
              << " dB\n"
              << "pixels that differ: " << causes.primitive << " see another primitive, "
              << causes.shadow << " another shadow, " << causes.rounding << " rounding only\n"
              << (agreement.agree ? "agree" : "DISAGREE") << "\n";

    if (!options.report.empty()) {
        const std::filesystem::path folder = options.report;
        std::error_code error;
        std::filesystem::create_directories(folder, error);
        if (error) throw InputError("--report " + folder.string() + ": " + error.message());
        // cli.md: no partial output, so a failure removes what this report wrote before it.
        const std::filesystem::path files[] = {folder / "gpu.png", folder / "cpu.png",
                                               folder / "diff.png"};
        const Image images[] = {gpu.colour, cpu.colour, differenceHeatMap(gpu.colour, cpu.colour)};
        const Encoding encodings[] = {scene.encoding, scene.encoding, Encoding::Linear};
        for (int i = 0; i < 3; ++i) {
            try {
                writeImage(images[i], files[i], encodings[i]);
            } catch (const InputError&) {
                for (int j = 0; j < i; ++j) std::filesystem::remove(files[j], error);
                throw;
            }
        }
        std::cout << "report: " << (folder / "gpu.png").string() << ", cpu.png, diff.png\n";
    }
    return agreement.agree ? kExitOk : kExitDisagree;
}

}  // namespace

Command addCompareCommand(CLI::App& app) {
    auto options = std::make_shared<CompareOptions>();
    CLI::App* compare = app.add_subcommand(
        "compare", "render a scene on both backends and print how well they agree");
    compare->add_option("SCENE", options->scene, "a .json scene (default: the built-in one)");
    compare->add_option("--report", options->report, "write gpu.png, cpu.png and diff.png here");
    options->overrides.addTo(*compare);
    options->gltf.addTo(*compare);
    options->gpu.addTo(*compare);
    return [options] { return runCompare(*options); };
}

}  // namespace umbra::cli
