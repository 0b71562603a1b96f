// host/regions and RenderSettings::region: a region's pixels are the full render's there on
// both backends, the plan's regions tile the image and share its cost, and a part's sidecar
// says which render it belongs to.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "image/agreement.h"
#include "regions/part.h"
#include "regions/plan.h"
#include "support/both_backends.h"

namespace umbra {
namespace {

using test::BackendKind;

// The Whitted scene (mirror, glass, shadows) at an odd size with 4 samples per pixel.
PackedScene whitted(int width = 37, int height = 23, int samples = 4) {
    Scene scene = loadScene(UMBRA_SOURCE_DIR "/scenes/whitted.json");
    scene.camera.width = width;
    scene.camera.height = height;
    scene.samples = samples;
    return pack(scene);
}

Image renderRegion(const PackedScene& scene, Aov aov, BackendKind kind,
                   std::optional<Region> region) {
    RenderSettings settings;
    settings.aov = aov;
    settings.region = region;
    if (kind == BackendKind::Gpu) return test::sharedRenderer().render(scene, settings);
    return test::cpuReference()->render(scene, settings);
}

// The pixels of `region` cut out of a full image.
Image crop(const Image& full, const Region& region) {
    Image image(region.width, region.height, full.kind);
    for (int y = 0; y < region.height; ++y)
        for (int x = 0; x < region.width; ++x) image.at(x, y) = full.at(region.x + x, region.y + y);
    return image;
}

class Regions : public ::testing::TestWithParam<BackendKind> {};

// cli.md --region: the same camera rays, samples and debug outputs as the full image. The
// CPU reference gives the very same floats; the shader the same within shading.md §6 (on one
// device and build it gives the same floats too, but the contract is §6).
TEST_P(Regions, ARegionHoldsTheFullRendersPixelsForEveryOutput) {
    const PackedScene scene = whitted();
    const Region regions[] = {
        {0, 0, 37, 23}, {5, 3, 11, 7}, {36, 22, 1, 1}, {0, 22, 37, 1}, {17, 0, 1, 23}};
    for (Aov aov : {Aov::None, Aov::Depth, Aov::Normal, Aov::Primitive, Aov::Shadow}) {
        const Image full = renderRegion(scene, aov, GetParam(), std::nullopt);
        for (const Region& region : regions) {
            SCOPED_TRACE(regionText(region) + " aov " + std::to_string(aovConstant(aov)));
            const Image part = renderRegion(scene, aov, GetParam(), region);
            ASSERT_EQ(part.width, region.width);
            ASSERT_EQ(part.height, region.height);
            EXPECT_EQ(part.kind, full.kind);
            const Image expected = crop(full, region);
            if (GetParam() == BackendKind::Cpu) {
                EXPECT_EQ(part.pixels, expected.pixels);
            } else if (aov == Aov::None) {
                EXPECT_TRUE(compareImages(part, expected).agree);
            } else {
                for (std::size_t i = 0; i < part.pixels.size(); ++i)
                    EXPECT_LE(glm::length(part.pixels[i] - expected.pixels[i]), 1e-4f) << i;
            }
        }
    }
}

TEST_P(Regions, ARegionOutsideTheImageIsRefused) {
    const PackedScene scene = whitted(8, 6, 1);
    for (const Region& region :
         {Region{0, 0, 9, 6}, Region{-1, 0, 2, 2}, Region{7, 5, 2, 1}, Region{0, 0, 0, 1},
          Region{8, 0, 1, 1}, Region{1, 1, 2147483647, 1}}) {
        SCOPED_TRACE(regionText(region));
        try {
            renderRegion(scene, Aov::None, GetParam(), region);
            ADD_FAILURE() << "rendered";
        } catch (const InputError& error) {
            EXPECT_NE(std::string(error.what()).find("not a rectangle inside the 8x6 image"),
                      std::string::npos)
                << error.what();
        }
    }
}

UMBRA_ON_BOTH_BACKENDS(Regions);

// A region taller than a band: the GPU renders and reads it back band by band (here 3 rows
// each, so a band starts inside a tile and the last band is short).
TEST(RegionBands, ARegionAcrossBandsIsTheFullRendersPixels) {
    GpuOptions options;
    options.validation = true;
    options.maxBandRows = 3;
    VulkanRenderer banded(options);
    const PackedScene scene = whitted();
    RenderSettings settings;
    const Image full = test::sharedRenderer().render(scene, settings);
    for (const Region& region :
         {Region{3, 2, 11, 13}, Region{0, 0, 37, 23}, Region{36, 1, 1, 22}}) {
        SCOPED_TRACE(regionText(region));
        settings.region = region;
        const Image part = banded.render(scene, settings);
        EXPECT_TRUE(compareImages(part, crop(full, region)).agree);
        // Each band's pixels in their place: the region's rows against the unbanded render's.
        const Image unbanded = test::sharedRenderer().render(scene, settings);
        EXPECT_EQ(part.pixels, unbanded.pixels);
    }
}

// How many regions cover each pixel.
std::vector<int> coverage(const std::vector<Region>& regions, int width, int height) {
    std::vector<int> count(static_cast<std::size_t>(width) * height, 0);
    for (const Region& r : regions) {
        EXPECT_GE(r.width, 1);
        EXPECT_GE(r.height, 1);
        for (int y = r.y; y < r.y + r.height; ++y)
            for (int x = r.x; x < r.x + r.width; ++x)
                ++count.at(static_cast<std::size_t>(y) * width + x);
    }
    return count;
}

CostMap uniformCosts(int columns, int rows) {
    return {columns, rows, std::vector<double>(static_cast<std::size_t>(columns) * rows, 1.0)};
}

TEST(Plan, RegionsTileTheImageExactlyForAnyTaskCount) {
    struct Case {
        int width, height, tasks;
    };
    for (const Case& c :
         {Case{1, 1, 1}, Case{97, 61, 1}, Case{97, 61, 2}, Case{97, 61, 7}, Case{3, 3, 9},
          Case{5, 1, 5}, Case{1, 7, 4}, Case{640, 480, 64}, Case{4, 3, 11}}) {
        SCOPED_TRACE(std::to_string(c.width) + "x" + std::to_string(c.height) + " " +
                     std::to_string(c.tasks));
        const CostMap costs = uniformCosts(std::min(c.width, 16), std::min(c.height, 16));
        const std::vector<Region> regions = planRegions(costs, c.width, c.height, c.tasks);
        EXPECT_EQ(regions.size(), static_cast<std::size_t>(c.tasks));
        const std::vector<int> count = coverage(regions, c.width, c.height);
        EXPECT_TRUE(std::all_of(count.begin(), count.end(), [](int n) { return n == 1; }));
        // Row-major order of the first pixels.
        EXPECT_TRUE(std::is_sorted(
            regions.begin(), regions.end(),
            [](const Region& a, const Region& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; }));
    }
    EXPECT_THROW(planRegions(uniformCosts(2, 2), 2, 2, 5), std::invalid_argument);
    EXPECT_THROW(planRegions(uniformCosts(2, 2), 2, 2, 0), std::invalid_argument);
}

// Regions share the cost, not the pixels: with the left quarter 13 times as dear, two
// tasks cut far left of the middle, and each gets half the cost.
TEST(Plan, RegionsShareTheExpectedCost) {
    CostMap costs = uniformCosts(8, 4);
    for (int j = 0; j < 4; ++j) {
        costs.cost[static_cast<std::size_t>(j) * 8] = 13.0;
        costs.cost[static_cast<std::size_t>(j) * 8 + 1] = 13.0;
    }
    const double total = regionCost(costs, 800, 400, {0, 0, 800, 400});
    EXPECT_DOUBLE_EQ(total, 4 * (2 * 13.0 + 6));
    const std::vector<Region> two = planRegions(costs, 800, 400, 2);
    ASSERT_EQ(two.size(), 2u);
    EXPECT_LT(two[0].width, 200);
    EXPECT_NEAR(regionCost(costs, 800, 400, two[0]) / total, 0.5, 0.01);
    for (int tasks : {3, 5, 16}) {
        const std::vector<Region> regions = planRegions(costs, 800, 400, tasks);
        for (const Region& r : regions)
            EXPECT_NEAR(regionCost(costs, 800, 400, r) * tasks / total, 1.0, 0.05) << regionText(r);
    }
}

// The CPU reference's rays per cell: a sky cell one camera ray, a lit sphere cell one camera
// ray and one shadow ray per light; the same map every time.
TEST(Plan, TheCostIsTheRaysOfEachCellsCentreSample) {
    Scene scene = test::onePixelScene();
    scene.camera.width = 40;
    scene.camera.height = 40;
    scene.camera.fov = 60.0f;
    scene.materials.push_back(test::material(vec3(0.5f)));
    scene.spheres.push_back({vec3(0.0f, 0.0f, 0.0f), 1.0f, 0});  // 6.9 pixels in radius
    scene.lights.push_back(test::pointLight({0, 0, 5}));
    scene.lights.push_back(test::pointLight({5, 5, 5}));
    const PackedScene packed = pack(scene);
    const CostMap costs = estimateCost(packed, 8);
    ASSERT_EQ(costs.columns, 8);
    ASSERT_EQ(costs.rows, 8);
    EXPECT_EQ(costs.cost.front(), 1.0);     // a corner: sky
    EXPECT_EQ(costs.cost[3 * 8 + 3], 3.0);  // the centre: the sphere, two lights
    EXPECT_EQ(estimateCost(packed, 8).cost, costs.cost);
    EXPECT_EQ(estimateCost(packed, 64).columns, 40);  // never more cells than pixels
}

// The sidecar's fingerprint changes with every input of the pixels and nothing else.
TEST(Part, TheFingerprintIsTheRendersInputs) {
    const PackedScene scene = whitted(16, 8, 1);
    const std::string base = renderFingerprint(scene, Aov::None, Encoding::Srgb);
    EXPECT_EQ(base, renderFingerprint(whitted(16, 8, 1), Aov::None, Encoding::Srgb));
    EXPECT_NE(base, renderFingerprint(whitted(16, 9, 1), Aov::None, Encoding::Srgb));
    EXPECT_NE(base, renderFingerprint(whitted(16, 8, 4), Aov::None, Encoding::Srgb));
    EXPECT_NE(base, renderFingerprint(scene, Aov::Depth, Encoding::Srgb));
    EXPECT_NE(base, renderFingerprint(scene, Aov::None, Encoding::Linear));
    PackedScene moved = scene;
    moved.lights.at(0).position.x += 0.5f;
    EXPECT_NE(base, renderFingerprint(moved, Aov::None, Encoding::Srgb));
    PackedScene exposed = scene;
    exposed.uniforms.exposure.x *= 2.0f;
    EXPECT_NE(base, renderFingerprint(exposed, Aov::None, Encoding::Srgb));
    PackedScene withOptions = scene;
    withOptions.uniforms.options.x = 3;  // the backend's, not the render's
    EXPECT_EQ(base, renderFingerprint(withOptions, Aov::None, Encoding::Srgb));
}

TEST(Part, TheSidecarReadsBackWhatWasWritten) {
    const auto folder =
        std::filesystem::temp_directory_path() / ("umbra-part-" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder);
    Image image(3, 2);
    image.at(2, 1) = vec3(0.25f, 0.5f, 1.0f);
    PartInfo info;
    info.render = "0123";
    info.width = 10;
    info.height = 5;
    info.region = {7, 3, 3, 2};
    info.aov = Aov::Normal;
    info.encoding = Encoding::Linear;
    info.scene = "a.json";
    info.backend = "cpu";
    writePart(image, folder / "p.pfm", info);
    const PartInfo read = readPartInfo(folder / "p.pfm");
    EXPECT_EQ(read.render, "0123");
    EXPECT_EQ(read.width, 10);
    EXPECT_EQ(read.height, 5);
    EXPECT_EQ(read.region, (Region{7, 3, 3, 2}));
    EXPECT_EQ(read.aov, Aov::Normal);
    EXPECT_EQ(read.encoding, Encoding::Linear);
    EXPECT_EQ(read.imageHash.size(), 32u);
    EXPECT_EQ(read.scene, "a.json");

    // A sidecar whose region leaves its image, or that is not one, is refused.
    std::ofstream(folder / "q.pfm.json")
        << R"({"umbra": "region", "version": 1, "render": "0", "width": 10, "height": 5,
              "region": [8, 0, 3, 1], "output": "color", "encoding": "srgb", "imageHash": "0"})";
    EXPECT_THROW(readPartInfo(folder / "q.pfm"), InputError);
    std::ofstream(folder / "r.pfm.json") << R"({"umbra": "scene"})";
    EXPECT_THROW(readPartInfo(folder / "r.pfm"), InputError);
    EXPECT_THROW(readPartInfo(folder / "missing.pfm"), InputError);
    std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace umbra
