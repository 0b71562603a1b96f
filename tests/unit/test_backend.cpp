// The one interface of both backends (host/backend/backend.h): what each says it is, and
// the statistics it fills, each time labelled with the clock that measured it.
#include <gtest/gtest.h>

#include "support/both_backends.h"

namespace umbra {
namespace {

using test::BackendKind;

class BackendInterface : public test::BothBackends {};

// A 4x3 orthographic view filled by a plane, one point light in front: 12 camera rays and
// 12 shadow rays.
Scene litPlane() {
    Scene scene = test::onePixelScene();
    scene.camera.projection = Projection::Orthographic;
    scene.camera.orthoHeight = 4.0f;
    scene.camera.width = 4;
    scene.camera.height = 3;
    scene.materials.push_back(test::material(vec3(0.5f)));
    scene.planes.push_back(test::facingPlane());
    scene.lights.push_back(test::pointLight({0, 0, 3}));
    return scene;
}

TEST_P(BackendInterface, FillsTheStatsWithTheirClocks) {
    const PackedScene packed = pack(litPlane());
    RenderStats stats;
    stats.rays = 99;  // render() starts from empty stats
    const Image image = test::render(packed, Aov::None, GetParam(), 0, &stats);
    EXPECT_EQ(image.width, 4);
    EXPECT_EQ(image.height, 3);
    EXPECT_EQ(stats.rays, 24u);
    EXPECT_EQ(stats.total.clock, Clock::Host);
    EXPECT_GT(stats.total.seconds, 0.0);
    EXPECT_GT(stats.shader.seconds, 0.0);
    EXPECT_LE(stats.shader.seconds, stats.total.seconds);
    if (GetParam() == BackendKind::Gpu) {
        EXPECT_EQ(stats.shader.clock, Clock::Device);  // lavapipe's queue has timestamps
        EXPECT_EQ(stats.upload.clock, Clock::Host);
        EXPECT_EQ(stats.readback.clock, Clock::Host);
        EXPECT_LE(stats.upload.seconds + stats.readback.seconds, stats.total.seconds);
    } else {
        EXPECT_EQ(stats.shader.clock, Clock::Host);
        EXPECT_EQ(stats.upload.clock, Clock::None);
        EXPECT_EQ(stats.readback.clock, Clock::None);
        EXPECT_EQ(stats.upload.seconds, 0.0);
        EXPECT_EQ(stats.readback.seconds, 0.0);
    }
}

TEST(BackendNames, SayWhichBackendAndDevice) {
    VulkanRenderer& gpu = test::sharedRenderer();
    EXPECT_EQ(gpu.name(), "gpu");
    EXPECT_EQ(gpu.device(), gpu.deviceInfo().name);
    EXPECT_NE(gpu.device().find("llvmpipe"), std::string::npos) << gpu.device();
    EXPECT_FALSE(gpu.driver().empty());

    const ReferenceRenderer one(1);
    EXPECT_EQ(one.name(), "cpu");
    EXPECT_EQ(one.device(), "cpu reference, 1 thread");
    EXPECT_EQ(ReferenceRenderer(3).device(), "cpu reference, 3 threads");
    EXPECT_GE(ReferenceRenderer(0).threads(), 1u);  // 0: every core
}

// RenderSettings::keepScene, as umbra bench renders its frames: the same scene again keeps
// its buffers and gives the same image; another scene is uploaded and rendered as itself.
TEST(KeptScene, TheSameSceneAgainGivesItsImageAndAnotherSceneItsOwn) {
    VulkanRenderer& gpu = test::sharedRenderer();
    RenderSettings keep;
    keep.keepScene = true;
    const PackedScene first = pack(litPlane());
    Scene brighter = litPlane();
    brighter.materials[0].diffuse = vec3(0.9f);
    const PackedScene second = pack(brighter);

    RenderStats stats;
    const Image once = gpu.render(first, keep, &stats);
    EXPECT_EQ(stats.rays, 24u);
    const Image again = gpu.render(first, keep, &stats);
    EXPECT_EQ(stats.rays, 24u);  // the counter starts at 0 each time
    EXPECT_EQ(again.pixels, once.pixels);

    const Image other = gpu.render(second, keep, &stats);
    const Image otherAlone = gpu.render(second, {}, &stats);  // drops what was kept
    EXPECT_EQ(other.pixels, otherAlone.pixels);
    EXPECT_GT(other.at(1, 1).x, once.at(1, 1).x);
}

TEST(ClockNames, AreTheLabelsThatReportsPrint) {
    EXPECT_EQ(clockName(Clock::Device), "GPU timestamps");
    EXPECT_EQ(clockName(Clock::Host), "host wall clock");
    EXPECT_EQ(clockName(Clock::None), "none");
}

UMBRA_ON_BOTH_BACKENDS(BackendInterface);

}  // namespace
}  // namespace umbra
