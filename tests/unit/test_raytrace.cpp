// shading.md §1 (camera rays, samples), §5 (per-sample clamping) and the --aov outputs.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "reference/camera.h"
#include "support/both_backends.h"

namespace umbra {
namespace {

using test::material;

using test::expectVec;

// A camera at the origin looking down -z with a 90° field of view: h = tan 45° = 1.
Scene squareCameraScene(int width, int height) {
    Scene scene;
    scene.camera.position = {0, 0, 0};
    scene.camera.target = {0, 0, -1};
    scene.camera.fov = 90.0f;
    scene.camera.width = width;
    scene.camera.height = height;
    return scene;
}

TEST(CameraRay, PixelCentresOfATwoByTwoImage) {
    const PackedScene packed = pack(squareCameraScene(2, 2));
    // Pixel (0, 0) is top left: u = (2 * 0.5 / 2 - 1) * 1 * 1 = -0.5, v = +0.5.
    const reference::Ray topLeft = reference::cameraRay(packed.uniforms, 0.5f, 0.5f);
    expectVec(topLeft.origin, {0, 0, 0});
    expectVec(topLeft.direction, glm::normalize(vec3(-0.5f, 0.5f, -1.0f)));
    const reference::Ray bottomRight = reference::cameraRay(packed.uniforms, 1.5f, 1.5f);
    expectVec(bottomRight.direction, glm::normalize(vec3(0.5f, -0.5f, -1.0f)));
}

TEST(CameraRay, AspectRatioWidensU) {
    const PackedScene packed = pack(squareCameraScene(4, 2));
    // x + sx = 3.5 of W = 4: u = (7/4 - 1) * 2 * 1 = 1.5; y + sy = 0.5 of H = 2: v = 0.5.
    const reference::Ray ray = reference::cameraRay(packed.uniforms, 3.5f, 0.5f);
    expectVec(ray.direction, glm::normalize(vec3(1.5f, 0.5f, -1.0f)));
}

TEST(CameraRay, CameraBasisFollowsTargetAndUp) {
    Scene scene = squareCameraScene(2, 2);
    scene.camera.position = {0, 0, 0};
    scene.camera.target = {5, 0, 0};  // forward +x, right = forward × up = +z
    const PackedScene packed = pack(scene);
    const reference::Ray ray = reference::cameraRay(packed.uniforms, 1.5f, 0.5f);
    expectVec(ray.direction, glm::normalize(vec3(1.0f, 0.5f, 0.5f)));
}

TEST(CameraRay, OrthographicRaysAreParallelAndOffset) {
    Scene scene = squareCameraScene(2, 2);
    scene.camera.projection = Projection::Orthographic;
    scene.camera.orthoHeight = 4.0f;  // h = 2
    const PackedScene packed = pack(scene);
    const reference::Ray ray = reference::cameraRay(packed.uniforms, 0.5f, 1.5f);
    // u = -0.5 * 1 * 2 = -1, v = -0.5 * 2 = -1: starts at C + u right + v up'.
    expectVec(ray.origin, {-1, -1, 0});
    expectVec(ray.direction, {0, 0, -1});
}

TEST(SamplePosition, GridPositionsOfFourSamples) {
    EXPECT_FLOAT_EQ(reference::samplePosition(0, 0, 2).x, 0.25f);
    EXPECT_FLOAT_EQ(reference::samplePosition(1, 0, 2).x, 0.75f);
    EXPECT_FLOAT_EQ(reference::samplePosition(1, 1, 2).y, 0.75f);
    EXPECT_FLOAT_EQ(reference::samplePosition(0, 0, 1).x, 0.5f);
}

class Samples : public test::BothBackends {};
class DebugOutput : public test::BothBackends {};
UMBRA_ON_BOTH_BACKENDS(Samples);
UMBRA_ON_BOTH_BACKENDS(DebugOutput);

// One pixel, orthographic, seeing x in [-0.5, 0.5]; a bright emissive triangle covers x > 0.
Scene halfCoveredPixelScene(int samples) {
    Scene scene;
    scene.camera.position = {0, 0, 5};
    scene.camera.target = {0, 0, 0};
    scene.camera.projection = Projection::Orthographic;
    scene.camera.orthoHeight = 1.0f;
    scene.camera.width = scene.camera.height = 1;
    scene.samples = samples;
    Material glow = material(vec3(0.0f));
    glow.emissive = vec3(4.0f);
    scene.materials.push_back(glow);
    scene.triangles.push_back({{vec3(0.001f, -10, 0), vec3(20, -10, 0), vec3(0.001f, 10, 0)},
                               {},
                               0});
    return scene;
}

TEST_P(Samples, HalfCoveredPixelAveragesClampedSamples) {
    // 2x2 samples at x = ±0.25: two see the triangle (4, clamped to 1), two the black
    // background: (1 + 1 + 0 + 0) / 4. Without per-sample clamping it would be 2 → 1.
    expectVec(render(halfCoveredPixelScene(4)).at(0, 0), vec3(0.5f));
    // 1 sample at the centre, x = 0: misses (the edge is at 0.001).
    expectVec(render(halfCoveredPixelScene(1)).at(0, 0), vec3(0.0f));
    // 4x4 samples at x = ±0.0625, ±0.1875, ±0.3125, ±0.4375: half of them hit.
    expectVec(render(halfCoveredPixelScene(16)).at(0, 0), vec3(0.5f));
}

TEST(Threads, OneThreadAndManyGiveTheSameImage) {
    Scene scene = defaultScene();
    scene.camera.width = 96;
    scene.camera.height = 64;
    const Image one = test::render(scene, Aov::None, test::BackendKind::Cpu, 1);
    const Image many = test::render(scene, Aov::None, test::BackendKind::Cpu, 7);
    ASSERT_EQ(one.pixels.size(), many.pixels.size());
    EXPECT_EQ(0, std::memcmp(one.pixels.data(), many.pixels.data(),
                             one.pixels.size() * sizeof(vec3)));
    // And the picture is not trivially empty.
    EXPECT_NE(one.at(48, 32), scene.background);
}

// A 3x1 image: left a sphere, middle a plane behind it, right nothing.
Scene aovScene() {
    Scene scene;
    scene.camera.position = {0, 0, 0};
    scene.camera.target = {0, 0, -1};
    scene.camera.projection = Projection::Orthographic;
    scene.camera.orthoHeight = 1.0f;  // pixel centres at x = -1, 0, 1
    scene.camera.width = 3;
    scene.camera.height = 1;
    scene.materials.push_back(material(vec3(1.0f)));
    scene.spheres.push_back({vec3(-1, 0, -5), 0.4f, 0});
    // The plane z = -8 behind both, seen by the right pixel only.
    scene.planes.push_back({vec3(0, 0, -8), glm::normalize(vec3(0, 0, 1)), 0});
    scene.triangles.push_back({{vec3(-0.5f, -1, -3), vec3(0.5f, -1, -3), vec3(0, 1, -3)},
                               {},
                               0});
    return scene;
}

TEST_P(DebugOutput, DepthIsTheHitDistance) {
    const Image depth = render(aovScene(), Aov::Depth);
    EXPECT_EQ(depth.kind, ImageKind::Depth);
    EXPECT_FLOAT_EQ(depth.at(0, 0).x, 4.6f);  // sphere front at z = -4.6
    EXPECT_FLOAT_EQ(depth.at(1, 0).x, 3.0f);  // the triangle
    EXPECT_FLOAT_EQ(depth.at(2, 0).x, 8.0f);  // the plane
}

TEST_P(DebugOutput, PrimitiveIdsCountSpheresThenPlanesThenTriangles) {
    Scene scene = aovScene();
    const Image ids = render(scene, Aov::Primitive);
    EXPECT_EQ(ids.at(0, 0).x, 0.0f);
    EXPECT_EQ(ids.at(1, 0).x, 2.0f);
    EXPECT_EQ(ids.at(2, 0).x, 1.0f);
    scene.planes.clear();
    EXPECT_EQ(render(scene, Aov::Primitive).at(2, 0).x, -1.0f);  // no hit
}

TEST_P(DebugOutput, NormalIsMappedToZeroOne) {
    const Image normals = render(aovScene(), Aov::Normal);
    expectVec(normals.at(0, 0), {0.5f, 0.5f, 1.0f});  // facing the camera: N = (0, 0, 1)
    expectVec(normals.at(1, 0), {0.5f, 0.5f, 1.0f});
}

TEST_P(DebugOutput, ShadowIsTheFractionOfLightsThatReachTheSurface) {
    Scene scene = test::onePixelScene();
    scene.materials.push_back(material(vec3(1.0f)));
    scene.planes.push_back(test::facingPlane());
    scene.lights.push_back(test::directionalLight({0, 0, -1}));  // reaches P
    scene.lights.push_back(test::pointLight({4, 0, 4}));         // blocked by the sphere
    scene.spheres.push_back({vec3(2, 0, 2), 0.5f, 0});
    scene.lights.push_back(test::directionalLight({0, 0, 1}));   // behind the plane
    EXPECT_FLOAT_EQ(render(scene, Aov::Shadow).at(0, 0).x, 1.0f / 3.0f);
    scene.lights.clear();
    EXPECT_FLOAT_EQ(render(scene, Aov::Shadow).at(0, 0).x, 0.0f);
}

TEST_P(DebugOutput, DebugOutputsOfAMiss) {
    Scene scene = test::onePixelScene();
    scene.background = vec3(0.5f);
    EXPECT_FLOAT_EQ(render(scene, Aov::Depth).at(0, 0).x, 0.0f);
    EXPECT_FLOAT_EQ(render(scene, Aov::Normal).at(0, 0).x, 0.0f);
    EXPECT_FLOAT_EQ(render(scene, Aov::Shadow).at(0, 0).x, 0.0f);
    EXPECT_FLOAT_EQ(render(scene, Aov::Primitive).at(0, 0).x, -1.0f);
}

}  // namespace
}  // namespace umbra
