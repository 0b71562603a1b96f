// Known answers for shading.md §3 and §4: one-pixel scenes whose colour follows from the
// lighting equation by hand. The pixel's ray goes along -z and hits P = (0, 0, 0) with
// N = V = (0, 0, 1) unless a test says otherwise.
#include <cmath>

#include <gtest/gtest.h>

#include "reference/shade.h"
#include "support/both_backends.h"

namespace umbra {
namespace {

using test::directionalLight;
using test::facingPlane;
using test::material;
using test::onePixelScene;
using test::pointLight;

using test::expectVec;
constexpr float kPi = 3.14159265358979f;

// A unit vector in the x-z plane at `degrees` from +z towards +x.
vec3 tilted(float degrees) {
    const float a = degrees * kPi / 180.0f;
    return vec3(std::sin(a), 0.0f, std::cos(a));
}

// These suites run once per backend: the same hand-computed numbers for the CPU reference
// and the shader.
class Shade : public test::BothBackends {};
class Shadow : public test::BothBackends {};
class Clamp : public test::BothBackends {};
UMBRA_ON_BOTH_BACKENDS(Shade);
UMBRA_ON_BOTH_BACKENDS(Shadow);
UMBRA_ON_BOTH_BACKENDS(Clamp);

Scene planeScene(const Material& m) {
    Scene scene = onePixelScene();
    scene.materials.push_back(m);
    scene.planes.push_back(facingPlane());
    return scene;
}

TEST_P(Shade, AmbientOnlyIsAmbientLightTimesAmbientColour) {
    Material m = material(vec3(0.9f));
    m.ambient = {0.5f, 0.5f, 1.0f};
    Scene scene = planeScene(m);
    scene.ambient = {0.2f, 0.4f, 0.3f};
    expectVec(renderOnePixel(scene), {0.1f, 0.2f, 0.3f});
}

TEST_P(Shade, EmissiveAddsToAmbientAndNeedsNoLight) {
    Material m = material(vec3(0.9f));
    m.ambient = vec3(0.5f);
    m.emissive = {0.25f, 0.0f, 0.5f};
    Scene scene = planeScene(m);
    scene.ambient = vec3(0.2f);
    expectVec(renderOnePixel(scene), {0.35f, 0.1f, 0.6f});
}

TEST_P(Shade, DiffuseAt60DegreesIsHalf) {
    Scene scene = planeScene(material(vec3(0.8f, 0.6f, 0.4f)));
    // L = tilted(60): L · N = cos 60° = 0.5; diff = 0.5 * (1, 1, 1) ⊗ D_M.
    scene.lights.push_back(directionalLight(-tilted(60.0f), vec3(1.0f), vec3(0.0f)));
    expectVec(renderOnePixel(scene), {0.4f, 0.3f, 0.2f});
}

TEST_P(Shade, SpecularPeakIsTheFullSpecularColour) {
    for (float shininess : {1.0f, 10.0f, 100.0f}) {
        Scene scene = planeScene(material(vec3(0.0f), vec3(0.5f, 0.25f, 1.0f), shininess));
        // L = N = V: R = V, sStr = 1, pow(1, s) = 1 for every shininess.
        scene.lights.push_back(directionalLight({0, 0, -1}));
        expectVec(renderOnePixel(scene), {0.5f, 0.25f, 1.0f});
    }
}

TEST_P(Shade, SpecularFallsOffAsCosineOfTwiceTheAngleToThePower) {
    // Light 20° off the normal, V = N: R is 20° off V, so V · R = cos 20° = 0.9396926.
    const float expected[][2] = {{1.0f, 0.9396926f}, {10.0f, 0.5368564f}, {100.0f, 0.0019888f}};
    for (const auto& [shininess, value] : expected) {
        Scene scene = planeScene(material(vec3(0.0f), vec3(1.0f), shininess));
        scene.lights.push_back(directionalLight(-tilted(20.0f), vec3(0.0f), vec3(1.0f)));
        expectVec(renderOnePixel(scene), vec3(value), 2e-6f);
    }
}

TEST_P(Shade, BlinnUsesTheHalfVector) {
    Material m = material(vec3(0.0f), vec3(1.0f), 10.0f);
    m.model = ShadingModel::Blinn;
    Scene scene = planeScene(m);
    // L 40° off N, V = N: H is 20° off N, N · H = cos 20°, pow(cos 20°, 10) = 0.5368564.
    scene.lights.push_back(directionalLight(-tilted(40.0f), vec3(0.0f), vec3(1.0f)));
    expectVec(renderOnePixel(scene), vec3(0.5368564f), 2e-6f);
}

TEST(ShadeReference, NoLightAndNoSpecularFromBehindTheSurface) {
    // Called directly, to look at a surface from a grazing angle with the light behind it,
    // where V · R > 0 although L · N < 0.
    Scene scene;
    scene.materials.push_back(material(vec3(1.0f), vec3(1.0f), 1.0f));
    const vec3 V = glm::normalize(vec3(1.0f, 0.0f, 0.1f));
    const vec3 L = glm::normalize(vec3(-1.0f, 0.0f, -0.05f));
    scene.lights.push_back(directionalLight(-L));
    const PackedScene packed = pack(scene);
    const vec3 N = {0, 0, 1};
    const vec3 R = 2.0f * glm::dot(L, N) * N - L;
    ASSERT_LT(glm::dot(L, N), 0.0f);
    ASSERT_GT(glm::dot(V, R), 0.0f);

    const reference::Surface surface = {vec3(0.0f), N, N, true, 0};
    float shadow = -1.0f;
    const vec3 lit = reference::shade(packed, {V * 5.0f, -V}, surface, packed.materials[0], shadow);
    expectVec(lit, vec3(0.0f));
    EXPECT_EQ(shadow, 0.0f);
}

TEST_P(Shade, AttenuationDividesByTheQuadratic) {
    Scene scene = planeScene(material(vec3(1.0f)));
    Light light = pointLight({0, 0, 2}, vec3(1.0f), vec3(0.0f));
    light.attenuation = {1.0f, 0.5f, 0.25f};  // d = 2: 1 + 1 + 1 = 3
    scene.lights.push_back(light);
    expectVec(renderOnePixel(scene), vec3(1.0f / 3.0f));
}

TEST(ShadeReference, RangeWindowFadesToZeroAtTheRange) {
    const gpu::Light packed = [] {
        Scene scene;
        Light light = pointLight({0, 0, 0});
        light.range = 4.0f;
        scene.lights.push_back(light);
        return pack(scene).lights[0];
    }();
    EXPECT_FLOAT_EQ(reference::attenuation(packed, 2.0f), 1.0f - 0.0625f);  // 1 - (2/4)^4
    EXPECT_FLOAT_EQ(reference::attenuation(packed, 4.0f), 0.0f);
    EXPECT_FLOAT_EQ(reference::attenuation(packed, 5.0f), 0.0f);
    EXPECT_FLOAT_EQ(reference::attenuation(packed, 0.0f), 1.0f);
}

TEST_P(Shade, LightBeyondItsRangeGivesOnlyAmbient) {
    Material m = material(vec3(1.0f));
    m.ambient = vec3(1.0f);
    Scene scene = planeScene(m);
    scene.ambient = vec3(0.1f);
    Light light = pointLight({0, 0, 3});
    light.range = 2.5f;
    scene.lights.push_back(light);
    expectVec(renderOnePixel(scene), vec3(0.1f));
}

// A spot at (0, 0, 2) aimed `offAxisDegrees` away from P, cone 10°..20°.
Scene spotScene(float offAxisDegrees) {
    Scene scene = planeScene(material(vec3(1.0f)));
    Light spot = pointLight({0, 0, 2}, vec3(1.0f), vec3(0.0f));
    spot.type = LightType::Spot;
    spot.direction = -tilted(offAxisDegrees);
    spot.innerAngle = 10.0f;
    spot.outerAngle = 20.0f;
    scene.lights.push_back(spot);
    return scene;
}

TEST_P(Shade, SpotInsideTheInnerConeIsFull) {
    expectVec(renderOnePixel(spotScene(0.0f)), vec3(1.0f));
    expectVec(renderOnePixel(spotScene(9.0f)), vec3(1.0f));
}

TEST_P(Shade, SpotBetweenTheConesIsTheSquaredSmoothstep) {
    // 15° off axis: s = (cos 15° - cos 20°) / (cos 10° - cos 20°) = 0.581468, s² = 0.338105.
    expectVec(renderOnePixel(spotScene(15.0f)), vec3(0.338105f), 2e-5f);
}

TEST_P(Shade, SpotOutsideTheOuterConeIsDark) {
    expectVec(renderOnePixel(spotScene(21.0f)), vec3(0.0f));
}

TEST_P(Shade, SpotWithEqualAnglesHasAHardEdge) {
    Scene scene = spotScene(5.0f);
    Light& spot = scene.lights[0];
    spot.innerAngle = spot.outerAngle = 6.0f;
    // cos 5° - cos 6° = 0.00166 over max(0.001, 0) = 0.001: clamped to 1.
    expectVec(renderOnePixel(scene), vec3(1.0f));
    spot.innerAngle = spot.outerAngle = 4.0f;
    expectVec(renderOnePixel(scene), vec3(0.0f));
}

TEST_P(Shade, PointLightIsNotAttenuatedByDefault) {
    Scene scene = planeScene(material(vec3(0.5f)));
    scene.lights.push_back(pointLight({0, 0, 100}, vec3(1.0f), vec3(0.0f)));
    expectVec(renderOnePixel(scene), vec3(0.5f));
}

TEST_P(Shade, LightsAddUp) {
    Scene scene = planeScene(material(vec3(1.0f)));
    scene.lights.push_back(directionalLight({0, 0, -1}, vec3(0.25f, 0.0f, 0.0f), vec3(0.0f)));
    scene.lights.push_back(pointLight({0, 0, 1}, vec3(0.0f, 0.5f, 0.0f), vec3(0.0f)));
    expectVec(renderOnePixel(scene), {0.25f, 0.5f, 0.0f});
}

TEST_P(Shadow, OccluderBetweenSurfaceAndLightBlocksIt) {
    Material m = material(vec3(1.0f));
    m.ambient = vec3(1.0f);
    Scene scene = planeScene(m);
    scene.ambient = vec3(0.1f);
    // The light is off to the side (out of the camera ray's way), the sphere halfway to it.
    scene.lights.push_back(pointLight({4, 0, 4}, vec3(1.0f), vec3(0.0f)));
    scene.spheres.push_back({vec3(2, 0, 2), 0.5f, 0});
    expectVec(renderOnePixel(scene), vec3(0.1f));
}

TEST_P(Shadow, OccluderBeyondThePointLightCastsNoShadow) {
    Material m = material(vec3(1.0f));
    m.ambient = vec3(1.0f);
    Scene scene = planeScene(m);
    scene.ambient = vec3(0.1f);
    // L = (1, 0, 1)/√2, d = 2√2; the sphere on that line at distance 4√2 is past the light.
    scene.lights.push_back(pointLight({2, 0, 2}, vec3(1.0f), vec3(0.0f)));
    scene.spheres.push_back({vec3(4, 0, 4), 0.5f, 0});
    expectVec(renderOnePixel(scene), vec3(0.1f + std::sqrt(0.5f)));
}

TEST_P(Shadow, DirectionalLightIsBlockedAtAnyDistance) {
    Material m = material(vec3(1.0f));
    m.ambient = vec3(1.0f);
    Scene scene = planeScene(m);
    scene.ambient = vec3(0.1f);
    scene.lights.push_back(directionalLight(-glm::normalize(vec3(1, 0, 1)), vec3(1.0f),
                                            vec3(0.0f)));
    scene.spheres.push_back({vec3(400, 0, 400), 5.0f, 0});
    expectVec(renderOnePixel(scene), vec3(0.1f));
}

TEST_P(Shadow, TheSurfaceItselfDoesNotShadowItsLitSide) {
    // The shadow ray starts bias above the plane and leaves it: the pixel is fully lit.
    Scene scene = planeScene(material(vec3(1.0f)));
    scene.lights.push_back(directionalLight(-glm::normalize(vec3(1, 0, 1)), vec3(1.0f),
                                            vec3(0.0f)));
    expectVec(renderOnePixel(scene), vec3(std::sqrt(0.5f)));
}

TEST_P(Shadow, HitsWithinTheBiasOfTheLightDoNotBlock) {
    // shading.md §4: the shadow ray only counts hits at t < d - shadowBias.
    Scene scene = planeScene(material(vec3(1.0f)));
    scene.camera.position = {3, 0, 4};  // looks at P from the side, past the sphere below
    scene.shadowBias = 0.01f;
    scene.lights.push_back(pointLight({0, 0, 2}, vec3(1.0f), vec3(0.0f)));
    // Shadow ray from z = 0.01 towards z = 2: d - bias = 1.99, the ray's tMax.
    // A sphere whose near surface is at z = 2.005 (t = 1.995) is beyond it.
    scene.spheres.push_back({vec3(0, 0, 2.505f), 0.5f, 0});
    expectVec(renderOnePixel(scene), vec3(1.0f), 1e-5f);
    // Moved to near surface z = 1.985 (t = 1.975 < 1.99): blocked.
    scene.spheres[0].center.z = 2.485f;
    expectVec(renderOnePixel(scene), vec3(0.0f));
}

TEST_P(Clamp, ColoursOverOneAreClampedPerChannel) {
    Scene scene = planeScene(material(vec3(1.0f, 0.5f, 0.1f)));
    scene.lights.push_back(directionalLight({0, 0, -1}, vec3(4.0f), vec3(0.0f)));
    expectVec(renderOnePixel(scene), {1.0f, 1.0f, 0.4f});
}

TEST_P(Clamp, BackgroundIsClampedToo) {
    Scene scene = onePixelScene();
    scene.background = {2.0f, -1.0f, 0.5f};
    expectVec(renderOnePixel(scene), {1.0f, 0.0f, 0.5f});
}

}  // namespace
}  // namespace umbra
