// GPU against the CPU reference (DESIGN.md "Parity is checked on more than the final
// colour"): the primitive seen by every pixel first, then the colour per shading.md §6.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "image/agreement.h"
#include "image/write.h"
#include "random_scene.h"
#include "support/both_backends.h"

namespace umbra {
namespace {

namespace fs = std::filesystem;
using test::BackendKind;

struct Renders {
    Image colour;
    Image primitive;
    Image shadow;
};

Renders renderAll(const PackedScene& packed, BackendKind backend) {
    return {test::render(packed, Aov::None, backend), test::render(packed, Aov::Primitive, backend),
            test::render(packed, Aov::Shadow, backend)};
}

fs::path outputFolder(const std::string& name) {
    const char* dir = std::getenv("TEST_OUTPUT_DIR");
    const fs::path root = dir && *dir ? fs::path(dir) : fs::path(::testing::TempDir());
    return root / "umbra-parity" / name;
}

// Writes cpu.png, gpu.png and diff.png (DESIGN.md: a failing parity test leaves its images)
// and says where they are.
std::string writeFailureImages(const std::string& name, const Renders& cpu, const Renders& gpu) {
    const fs::path folder = outputFolder(name);
    fs::create_directories(folder);
    writeImage(cpu.colour, folder / "cpu.png", Encoding::Linear);
    writeImage(gpu.colour, folder / "gpu.png", Encoding::Linear);
    writeImage(differenceHeatMap(cpu.colour, gpu.colour), folder / "diff.png", Encoding::Linear);
    return "images: " + (folder / "cpu.png").string() + ", " + (folder / "gpu.png").string() +
           ", " + (folder / "diff.png").string();
}

void expectParity(const Scene& scene, const std::string& name) {
    const PackedScene packed = pack(scene);
    const Renders cpu = renderAll(packed, BackendKind::Cpu);
    const Renders gpu = renderAll(packed, BackendKind::Gpu);

    // DESIGN.md: the primitive ids match, but for the §6 allowance of 0.1% for edges where
    // one ulp flips a hit.
    const std::size_t pixels = cpu.colour.pixels.size();
    const std::size_t mismatches = primitiveMismatches(cpu.primitive, gpu.primitive);
    const bool primitivesAgree = withinAgreementShare(mismatches, pixels);
    const Agreement agreement = compareImages(cpu.colour, gpu.colour);

    ::testing::Test::RecordProperty("primitiveMismatches", std::to_string(mismatches));
    ::testing::Test::RecordProperty("pixelsOverTwo", std::to_string(agreement.pixelsOverTwo));
    ::testing::Test::RecordProperty("largestDifference", agreement.largestDifference);
    ::testing::Test::RecordProperty("meanAbsoluteDifferenceOfOthers",
                                    std::to_string(agreement.meanAbsoluteDifferenceOfOthers));
    if (primitivesAgree && agreement.agree) return;

    const DifferenceCauses causes = classifyDifferences(cpu.colour, gpu.colour, cpu.primitive,
                                                        gpu.primitive, cpu.shadow, gpu.shadow);
    std::ostringstream figures;
    figures << name << " (" << cpu.colour.width << "x" << cpu.colour.height << ", " << scene.samples
            << " samples): " << mismatches << " of " << pixels << " pixels see another primitive; "
            << agreement.pixelsOverTwo << " pixels over 2 levels ("
            << 100.0 * agreement.shareOverTwo << "%), largest " << agreement.largestDifference
            << " levels, mean of the other pixels " << agreement.meanAbsoluteDifferenceOfOthers
            << " levels; differing pixels by cause: " << causes.primitive << " primitive, "
            << causes.shadow << " shadow, " << causes.rounding << " rounding; "
            << writeFailureImages(name, cpu, gpu);
    ADD_FAILURE() << (primitivesAgree ? "" : "more than 0.1% of pixels see another primitive; ")
                  << (agreement.agree ? "" : "the colours disagree (shading.md §6); ")
                  << figures.str();
}

// gtest names allow only letters, digits and '_'.
std::string testName(std::string text) {
    std::replace_if(
        text.begin(), text.end(),
        [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
    return text;
}

// --- Every shipped scene, smaller and with its own samples ---

std::vector<std::string> shippedScenes() {
    std::vector<std::string> files;
    for (const fs::directory_entry& entry : fs::directory_iterator(UMBRA_SOURCE_DIR "/scenes"))
        if (entry.path().extension() == ".json") files.push_back(entry.path().filename().string());
    std::sort(files.begin(), files.end());
    return files;
}

class ShippedScene : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScene, AgreesWithReference) {
    Scene scene = loadScene(fs::path(UMBRA_SOURCE_DIR "/scenes") / GetParam());
    scene.camera.width = 160;
    scene.camera.height = 120;
    expectParity(scene, testName(fs::path(GetParam()).stem().string()));
}

INSTANTIATE_TEST_SUITE_P(Parity, ShippedScene, ::testing::ValuesIn(shippedScenes()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                             return testName(fs::path(info.param).stem().string());
                         });

// --- Every model of scenes/models (its models.json), loaded on its own and small ---

struct Model {
    std::string file;
    std::size_t triangles = 0;
    std::size_t images = 0;
    bool large = false;
};

// gtest prints a parameter in the test's name: the file, not its bytes.
void PrintTo(const Model& model, std::ostream* out) {
    *out << model.file;
}

std::vector<Model> shippedModels() {
    std::ifstream in(UMBRA_SOURCE_DIR "/scenes/models/models.json");
    const nlohmann::json manifest = nlohmann::json::parse(in);
    std::vector<Model> models;
    for (const auto& entry : manifest.at("models")) {
        models.push_back({entry.at("file").get<std::string>(),
                          entry.at("triangles").get<std::size_t>(),
                          entry.at("images").get<std::size_t>(), entry.value("large", false)});
    }
    return models;
}

class ShippedModel : public ::testing::TestWithParam<Model> {};

TEST_P(ShippedModel, LoadsWithItsTrianglesAndImagesAndAgreesWithReference) {
#if defined(__SANITIZE_ADDRESS__)
    if (GetParam().large) GTEST_SKIP() << "a million triangles take minutes under the sanitizers";
#endif
    const fs::path file = fs::path(UMBRA_SOURCE_DIR "/scenes/models") / GetParam().file;
    Scene scene = loadScene(file, [](const std::string&) {});
    EXPECT_EQ(scene.triangles.size(), GetParam().triangles);
    EXPECT_EQ(scene.images.size(), GetParam().images);
    scene.camera.width = 64;
    scene.camera.height = 48;
    expectParity(scene, testName(file.stem().string() + file.extension().string()));
}

INSTANTIATE_TEST_SUITE_P(Parity, ShippedModel, ::testing::ValuesIn(shippedModels()),
                         [](const ::testing::TestParamInfo<Model>& info) {
                             return testName(info.param.file);
                         });

// --- Seeded random scenes (random_scene.h) ---

class RandomScene : public ::testing::TestWithParam<std::uint32_t> {};

std::string seedName(std::uint32_t seed) {
    return "seed_" + std::to_string(seed);
}

TEST_P(RandomScene, AgreesWithReference) {
    expectParity(test::randomScene(GetParam()), seedName(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Parity, RandomScene, ::testing::Range<std::uint32_t>(1, 61),
                         [](const ::testing::TestParamInfo<std::uint32_t>& info) {
                             return seedName(info.param);
                         });

// --- Image sizes that are not whole tiles (the Vulkan backend's tiles are 256 pixels) ---

struct Size {
    int width;
    int height;
};

void PrintTo(const Size& size, std::ostream* out) {
    *out << size.width << "x" << size.height;
}

std::string sizeName(const Size& size) {
    return "default_" + std::to_string(size.width) + "x" + std::to_string(size.height);
}

class OddSize : public ::testing::TestWithParam<Size> {};

TEST_P(OddSize, DefaultSceneAgreesWithReference) {
    Scene scene = defaultScene();
    scene.camera.width = GetParam().width;
    scene.camera.height = GetParam().height;
    expectParity(scene, sizeName(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Parity, OddSize,
                         ::testing::Values(Size{333, 77}, Size{1, 1}, Size{257, 259}),
                         [](const ::testing::TestParamInfo<Size>& info) {
                             return sizeName(info.param);
                         });

}  // namespace
}  // namespace umbra
