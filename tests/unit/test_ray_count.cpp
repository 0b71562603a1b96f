// umbra bench's ray count (cli.md: primary plus shadow rays actually cast), counted by the
// shader and by the reference the same way, against counts worked out by hand.
#include <cstdint>

#include <gtest/gtest.h>

#include "scene/procedural_mesh.h"
#include "support/both_backends.h"

namespace umbra {
namespace {

using test::BackendKind;

class RayCount : public test::BothBackends {
protected:
    std::uint64_t raysOf(const Scene& scene, Aov aov = Aov::None) const {
        RenderStats stats;
        test::render(pack(scene), aov, GetParam(), 0, &stats);
        return stats.rays;
    }
};

constexpr int kWidth = 32;
constexpr int kHeight = 24;
constexpr std::uint64_t kPixels = kWidth * kHeight;

// An orthographic camera at z = 5 looking down -z at the plane z = 0, which fills the
// view: every primary ray hits it.
Scene planeFillingTheView() {
    Scene scene = test::onePixelScene();
    scene.camera.projection = Projection::Orthographic;
    scene.camera.orthoHeight = 2.0f;
    scene.camera.width = kWidth;
    scene.camera.height = kHeight;
    scene.materials.push_back(test::material(vec3(0.5f)));
    scene.planes.push_back(test::facingPlane());
    return scene;
}

TEST_P(RayCount, NothingHitIsOnePrimaryRayPerSample) {
    Scene scene = planeFillingTheView();
    scene.planes.clear();
    scene.lights.push_back(test::pointLight({0, 0, 3}));
    EXPECT_EQ(raysOf(scene), kPixels);
    scene.samples = 4;
    EXPECT_EQ(raysOf(scene), 4 * kPixels);
}

// shading.md §4: a light behind the surface (L · N <= 0) casts no shadow ray.
TEST_P(RayCount, EachHitCastsOneShadowRayPerLightInFront) {
    Scene scene = planeFillingTheView();
    EXPECT_EQ(raysOf(scene), kPixels);                           // no lights: primary rays only
    scene.lights.push_back(test::pointLight({0, 0, 3}));         // in front
    scene.lights.push_back(test::pointLight({0, 0, -3}));        // behind the plane
    scene.lights.push_back(test::directionalLight({0, 0, -1}));  // in front
    EXPECT_EQ(raysOf(scene), kPixels * (1 + 2));
    scene.samples = 9;
    EXPECT_EQ(raysOf(scene), 9 * kPixels * (1 + 2));
}

// A sphere behind the camera (no primary ray reaches it) shadows the middle of the plane
// from a light beyond it: those shadow rays are blocked, and still cast. The shadow's
// radius is 0.2 * 30 / (30 - 20) = 0.6; the view is 2 high.
TEST_P(RayCount, BlockedShadowRaysAreCountedToo) {
    Scene scene = planeFillingTheView();
    scene.spheres.push_back({vec3(0, 0, 20), 0.2f, 0});
    scene.lights.push_back(test::pointLight({0, 0, 30}));
    const Image shadow = render(scene, Aov::Shadow);
    EXPECT_EQ(shadow.at(kWidth / 2, kHeight / 2).x, 0.0f);  // in the sphere's shadow
    EXPECT_EQ(shadow.at(0, 0).x, 1.0f);                     // lit
    EXPECT_EQ(raysOf(scene), kPixels * 2);
}

// cli.md --aov: a debug output traces the first sample only, and casts shadow rays only
// for the shadow output.
TEST_P(RayCount, DebugOutputsTraceTheFirstSampleOnly) {
    Scene scene = planeFillingTheView();
    scene.samples = 4;
    scene.lights.push_back(test::pointLight({0, 0, 3}));
    EXPECT_EQ(raysOf(scene, Aov::Shadow), kPixels * 2);
    EXPECT_EQ(raysOf(scene, Aov::Depth), kPixels);
}

UMBRA_ON_BOTH_BACKENDS(RayCount);

// Workgroups that overhang the image (37 = 5 * 7 + 2, 23 = 7 * 3 + 2) count only the
// invocations inside it: every one reaches its subgroup's sum, none is counted twice. The
// same with the count of a device without subgroup arithmetic, invocation by invocation.
TEST(RayCountWorkgroups, OverhangingWorkgroupsCountThePixelsInside) {
    Scene scene = planeFillingTheView();
    scene.camera.width = 37;
    scene.camera.height = 23;
    scene.lights.push_back(test::pointLight({0, 0, 3}));
    const PackedScene packed = pack(scene);
    for (const bool subgroups : {true, false}) {
        for (const auto& [width, height] : {std::pair{7, 3}, {16, 16}, {1, 1}}) {
            GpuOptions options;
            options.validation = true;
            options.workgroupWidth = width;
            options.workgroupHeight = height;
            if (!subgroups) {
                options.defines = {ShaderDefine::parse("UMBRA_NO_SUBGROUP_ARITHMETIC")};
            }
            RenderStats stats;
            VulkanRenderer(options).render(packed, {}, &stats);
            EXPECT_EQ(stats.rays, 37u * 23u * 2u)
                << width << "x" << height << (subgroups ? "" : ", no subgroup arithmetic");
        }
    }
}

// The two backends count the same rays, function for function, on scenes that no hand
// count covers: the default scene (every light type, a BVH) and a bumpy mesh.
TEST(RayCountParity, BothBackendsCountTheSameRays) {
    Scene meshScene = test::onePixelScene();
    meshScene.camera.position = {0.0f, 0.6f, 3.2f};
    meshScene.materials.push_back(test::material(vec3(0.7f)));
    addBumpySphere(meshScene, 4000, vec3(0.0f), 1.0f, 0);
    meshScene.lights.push_back(test::pointLight({4, 5, 6}));
    meshScene.lights.push_back(test::pointLight({-5, 3, 2}));
    for (Scene scene : {defaultScene(), meshScene}) {
        scene.camera.width = 64;
        scene.camera.height = 48;
        const PackedScene packed = pack(scene);
        RenderStats cpu;
        RenderStats gpu;
        test::render(packed, Aov::None, BackendKind::Cpu, 0, &cpu);
        test::render(packed, Aov::None, BackendKind::Gpu, 0, &gpu);
        EXPECT_EQ(gpu.rays, cpu.rays);
        // More than the primary rays: shadow rays were cast and counted.
        EXPECT_GT(cpu.rays, std::uint64_t(64 * 48 * scene.samples));
    }
}

}  // namespace
}  // namespace umbra
