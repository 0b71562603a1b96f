// shading.md §7 (reflection, refraction, blending rays) and §5 (exposure, tone maps): known
// answers on both backends, each derived in its comment. Every scene is one pixel whose
// camera ray starts at (0, 0, 5) and goes along -z (test::onePixelScene), unless it says.
#include <cmath>
#include <functional>
#include <vector>

#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

#include "reference/raytrace.h"
#include "support/both_backends.h"

namespace umbra {
namespace {

using test::expectVec;
using test::glowing;
using test::material;

class SecondaryRays : public test::BothBackends {};
class ToneMapping : public test::BothBackends {};
UMBRA_ON_BOTH_BACKENDS(SecondaryRays);
UMBRA_ON_BOTH_BACKENDS(ToneMapping);

// A black material (lit = 0) that reflects and transmits.
Material mirror(vec3 reflective, vec3 transmissive = vec3(0.0f)) {
    Material m = material(vec3(0.0f));
    m.reflective = reflective;
    m.transmissive = transmissive;
    return m;
}

int addMaterial(Scene& scene, const Material& m) {
    scene.materials.push_back(m);
    return static_cast<int>(scene.materials.size()) - 1;
}

TEST_P(SecondaryRays, MirrorShowsTheEmissiveWallBehindTheCamera) {
    // The camera ray meets the mirror z = 0 head on: N = (0, 0, 1), the reflection
    // D - 2 (D · N) N = (0, 0, 1) goes back past the camera to the wall z = 10, which glows
    // (0.8, 0.6, 0.4). c = lit_mirror + k_r ⊗ E_wall = 0 + (0.5 * 0.8, 0.25 * 0.6, 1 * 0.4).
    Scene scene = test::onePixelScene();
    const int glass = addMaterial(scene, mirror({0.5f, 0.25f, 1.0f}));
    const int wall = addMaterial(scene, glowing({0.8f, 0.6f, 0.4f}));
    scene.planes.push_back({vec3(0.0f), vec3(0, 0, 1), glass});
    scene.planes.push_back({vec3(0, 0, 10), vec3(0, 0, -1), wall});
    expectVec(renderOnePixel(scene), {0.4f, 0.15f, 0.4f});

    // shading.md §7: with maxDepth 0 there is no reflection ray.
    scene.maxDepth = 0;
    expectVec(renderOnePixel(scene), vec3(0.0f));
}

TEST_P(SecondaryRays, RayThroughTheCentreOfAGlassSphereIsNotDeflected) {
    // At normal incidence cosθ = 1 and q = 1, so the refracted direction
    // normalize(η D + (η - 1) N) is D itself, on the way in (η = 1/1.5) and out (η = 1.5).
    // The ray goes on along the axis to a small glowing target 20 units behind the sphere,
    // which any deflection of more than 0.1 / 25 radians would miss (background black).
    Scene scene = test::onePixelScene();
    Material glassMaterial = mirror(vec3(0.0f), vec3(1.0f));
    glassMaterial.ior = 1.5f;
    const int glass = addMaterial(scene, glassMaterial);
    const int target = addMaterial(scene, glowing({0.2f, 0.4f, 0.6f}));
    scene.spheres.push_back({vec3(0.0f), 1.0f, glass});
    scene.spheres.push_back({vec3(0, 0, -20), 0.1f, target});
    // Camera ray (depth 0), inside the glass (1), out of it (2) to the target.
    expectVec(renderOnePixel(scene), {0.2f, 0.4f, 0.6f});
}

// A glass plane through the origin met from its back at angle θ to its normal: inside the
// glass, η = ior = 1.5, and the critical angle is asin(1 / 1.5) = 41.81°. The transmitted
// ray (-x, -z) reaches the glowing plane z = -1; the reflected one (-x, +z, since θ < 45°)
// meets nothing and sees the background.
Scene glassSeenFromInside(float degrees) {
    Scene scene = test::onePixelScene();
    scene.background = {0.0f, 0.0f, 1.0f};
    const int glass = addMaterial(scene, mirror(vec3(0.0f), vec3(1.0f)));
    const int floor = addMaterial(scene, glowing({1.0f, 0.0f, 0.0f}));
    const float theta = glm::radians(degrees);
    // Ng · D = cosθ > 0: the back.
    scene.planes.push_back({vec3(0.0f), vec3(std::sin(theta), 0.0f, -std::cos(theta)), glass});
    scene.planes.push_back({vec3(0, 0, -1), vec3(0, 0, 1), floor});
    return scene;
}

TEST_P(SecondaryRays, RefractionBelowTheCriticalAngle) {
    // θ = 40°: q = 1 - 2.25 sin²40° = 0.0703 > 0, the ray refracts with w_t = k_t = 1.
    expectVec(renderOnePixel(glassSeenFromInside(40.0f)), {1.0f, 0.0f, 0.0f});
}

TEST_P(SecondaryRays, TotalInternalReflectionAboveTheCriticalAngle) {
    // θ = 43°: q = 1 - 2.25 sin²43° = -0.0466 < 0, so w_r = k_r + k_t = 1 and no ray is
    // transmitted: the reflection sees the background.
    expectVec(renderOnePixel(glassSeenFromInside(43.0f)), {0.0f, 0.0f, 1.0f});
}

// A Fresnel mirror (F0 = 0.04, f90 = 1) met at angle θ; its reflection sees the white
// background, so the pixel is F itself.
Scene fresnelMirror(float degrees, bool givenReflective) {
    Scene scene = test::onePixelScene();
    scene.background = vec3(1.0f);
    Material m = material(vec3(0.0f));
    if (givenReflective) m.reflective = vec3(0.04f);
    m.ior = 1.5f;  // without reflective: F0 = ((1.5 - 1) / (1.5 + 1))² = 0.04
    m.fresnel = true;
    const int fresnel = addMaterial(scene, m);
    const float theta = glm::radians(degrees);
    scene.planes.push_back({vec3(0.0f), vec3(std::sin(theta), 0.0f, std::cos(theta)), fresnel});
    return scene;
}

TEST_P(SecondaryRays, SchlickWeightAtZeroAndSixtyDegrees) {
    // 0°: F = F0 = 0.04. 60°: cosθ = 0.5, F = 0.04 + 0.96 * 0.5^5 = 0.04 + 0.03 = 0.07.
    expectVec(renderOnePixel(fresnelMirror(0.0f, true)), vec3(0.04f));
    expectVec(renderOnePixel(fresnelMirror(60.0f, true)), vec3(0.07f), 1e-5f);
    expectVec(renderOnePixel(fresnelMirror(0.0f, false)), vec3(0.04f), 1e-7f);
    expectVec(renderOnePixel(fresnelMirror(60.0f, false)), vec3(0.07f), 1e-5f);
}

TEST_P(SecondaryRays, ThinPaneTransmitsWithoutBendingAndFresnelSplitsTheWeight) {
    // A thin Fresnel pane at 60° (F = 0.07, as above) in front of a small glowing sphere on
    // the axis: the reflection, along (0.87, 0, -0.5), passes it by and sees the black
    // background; the transmitted ray goes straight on (thin: D) with w_t = k_t (1 - F) =
    // 0.93 to the sphere's (0.5, 1, 0.25).
    Scene scene = test::onePixelScene();
    Material pane = mirror(vec3(0.04f), vec3(1.0f));
    pane.thin = true;
    pane.fresnel = true;
    const int glass = addMaterial(scene, pane);
    const int wall = addMaterial(scene, glowing({0.5f, 1.0f, 0.25f}));
    const float theta = glm::radians(60.0f);
    scene.planes.push_back({vec3(0.0f), vec3(std::sin(theta), 0.0f, std::cos(theta)), glass});
    scene.spheres.push_back({vec3(0, 0, -3), 0.2f, wall});
    expectVec(renderOnePixel(scene), 0.93f * vec3(0.5f, 1.0f, 0.25f), 1e-5f);
}

TEST_P(SecondaryRays, BlendedPaneOverAKnownColour) {
    // α = 0.25: c = α lit_pane + (1 - α) lit_wall = 0.25 (1, 0, 0) + 0.75 (0, 0, 1). The
    // blending ray keeps depth 0, so it is traced even with maxDepth 0.
    Scene scene = test::onePixelScene();
    Material pane = glowing({1.0f, 0.0f, 0.0f});
    pane.alphaMode = AlphaMode::Blend;
    pane.alpha = 0.25f;
    const int glass = addMaterial(scene, pane);
    const int wall = addMaterial(scene, glowing({0.0f, 0.0f, 1.0f}));
    scene.planes.push_back({vec3(0.0f), vec3(0, 0, 1), glass});
    scene.planes.push_back({vec3(0, 0, -1), vec3(0, 0, 1), wall});
    scene.maxDepth = 0;
    expectVec(renderOnePixel(scene), {0.25f, 0.0f, 0.75f});
}

TEST_P(SecondaryRays, UnlitSurfaceIsItsDiffuseColourAndSpawnsNoReflection) {
    // shading.md §3: lit = D_M, whatever the light; a reflective unlit surface has no
    // reflection ray (the wall behind the camera would add (1, 1, 1)).
    Scene scene = test::onePixelScene();
    scene.ambient = vec3(1.0f);
    scene.lights.push_back(test::directionalLight({0, 0, -1}));
    Material flat = mirror(vec3(1.0f));
    flat.diffuse = {0.2f, 0.3f, 0.4f};
    flat.ambient = vec3(1.0f);
    flat.emissive = vec3(1.0f);
    flat.unlit = true;
    const int unlit = addMaterial(scene, flat);
    const int wall = addMaterial(scene, glowing(vec3(1.0f)));
    scene.planes.push_back({vec3(0.0f), vec3(0, 0, 1), unlit});
    scene.planes.push_back({vec3(0, 0, 10), vec3(0, 0, -1), wall});
    expectVec(renderOnePixel(scene), {0.2f, 0.3f, 0.4f});
    EXPECT_EQ(render(scene, Aov::Shadow).at(0, 0), vec3(0.0f));  // cli.md: 0 where unlit
}

// shading.md §7's depth-first order with the 64-ray budget, modelled independently: the
// camera looks along -z between parallel planes at z = -3, -1, 1, 3 that glow 1 and have
// k_r = k_t = 0.45 (thin). Along the axis every ray meets the next plane in its direction;
// a hit spawns a reflection (turning back) and a transmission (going on). Weights 0.45^d
// stay above 1/256 up to depth 6, which would make up to 126 secondary rays.
struct RayTreeModel {
    std::vector<float> planes{-3.0f, -1.0f, 1.0f, 3.0f};
    int traced = 0;  // rays traced, the camera ray included
    float color = 0.0f;

    // The plane after z in direction `step` (±1), if there is one.
    bool nextPlane(float z, int step, float& hit) const {
        bool found = false;
        for (float plane : planes) {
            if ((plane - z) * float(step) > 0.0f &&
                (!found || std::fabs(plane - z) < std::fabs(hit - z))) {
                hit = plane;
                found = true;
            }
        }
        return found;
    }

    // Recursive on purpose: the shader's explicit stack must visit the rays in this order.
    void trace(float z, int step, float weight, int depth) {
        if (traced > gpu::kSecondaryRayBudget) return;  // the camera ray and 64 more
        ++traced;
        float hit = 0.0f;
        if (!nextPlane(z, step, hit)) return;  // background black
        color = color + weight * 1.0f;
        const float childWeight = weight * (1.0f * 0.45f);
        if (depth < 8 && childWeight >= 1.0f / 256.0f) {
            trace(hit, -step, childWeight, depth + 1);  // reflection first
            trace(hit, step, childWeight, depth + 1);   // then transmission
        }
    }
};

TEST_P(SecondaryRays, SixtyFourRayBudgetInAHallOfMirrors) {
    RayTreeModel model;
    model.trace(0.0f, -1, 1.0f, 0);
    ASSERT_EQ(model.traced, 1 + gpu::kSecondaryRayBudget);  // the budget is what stops it

    Scene scene = test::onePixelScene();
    scene.camera.position = {0.0f, 0.0f, 0.0f};
    scene.camera.target = {0.0f, 0.0f, -1.0f};
    scene.toneMap = ToneMap::None;  // the sum exceeds 1
    Material hall = glowing(vec3(1.0f));
    hall.reflective = vec3(0.45f);
    hall.transmissive = vec3(0.45f);
    hall.thin = true;
    const int m = addMaterial(scene, hall);
    for (float z : model.planes) scene.planes.push_back({vec3(0, 0, z), vec3(0, 0, 1), m});
    scene.maxDepth = 8;
    RenderStats stats;
    const Image image = test::render(pack(scene), Aov::None, GetParam(), 0, &stats);
    EXPECT_EQ(stats.rays, 1u + gpu::kSecondaryRayBudget);  // no lights: no shadow rays
    EXPECT_NEAR(image.at(0, 0).x, model.color, 1e-5f);
    EXPECT_GT(model.color, 2.0f);
}

TEST_P(SecondaryRays, MaxDepthZeroIsTheImageWithoutReflection) {
    // A reflective scene rendered with maxDepth 0 is the same scene without the reflective
    // key (no transmission: that would still colour the shadows, shading.md §4).
    Scene scene = test::onePixelScene();
    scene.camera.width = 24;
    scene.camera.height = 16;
    scene.ambient = vec3(0.1f);
    scene.lights.push_back(test::pointLight({2, 3, 4}));
    Material shiny = material({0.8f, 0.3f, 0.2f}, vec3(0.5f), 20.0f);
    scene.materials.push_back(shiny);
    shiny.reflective = vec3(0.7f);
    shiny.fresnel = true;
    scene.materials.push_back(shiny);
    scene.spheres.push_back({vec3(0.5f, 0.0f, 0.0f), 1.0f, 1});
    scene.spheres.push_back({vec3(-1.5f, 0.0f, -1.0f), 1.0f, 1});
    scene.planes.push_back({vec3(0, -1, 0), vec3(0, 1, 0), 1});
    Scene plain = scene;
    for (Material& m : plain.materials) m.reflective.reset();
    plain.materials[1].fresnel = false;
    scene.maxDepth = 0;
    EXPECT_EQ(render(scene).pixels, render(plain).pixels);
    scene.maxDepth = 4;
    EXPECT_NE(render(scene).pixels, render(plain).pixels);  // the reflections are seen
}

// --- shading.md §5 ---

// A glowing wall facing the camera: the sample's colour before exposure is E.
Scene glowingWall(vec3 emissive, ToneMap toneMap, float exposure = 0.0f) {
    Scene scene = test::onePixelScene();
    scene.materials.push_back(glowing(emissive));
    scene.planes.push_back(test::facingPlane());
    scene.toneMap = toneMap;
    scene.exposure = exposure;
    return scene;
}

TEST_P(ToneMapping, ClampAndNone) {
    expectVec(renderOnePixel(glowingWall({2.0f, 0.5f, 0.0f}, ToneMap::Clamp)), {1.0f, 0.5f, 0.0f});
    expectVec(renderOnePixel(glowingWall({2.0f, 0.5f, 0.0f}, ToneMap::None)), {2.0f, 0.5f, 0.0f});
}

TEST_P(ToneMapping, Reinhard) {
    // x / (1 + x): 1 -> 0.5, 3 -> 0.75, 0 -> 0.
    expectVec(renderOnePixel(glowingWall({1.0f, 3.0f, 0.0f}, ToneMap::Reinhard)),
              {0.5f, 0.75f, 0.0f});
}

TEST_P(ToneMapping, Aces) {
    // x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14): 1 -> 2.54 / 3.16 = 0.8037975;
    // 0.5 -> 0.6425 / 1.0425 = 0.6163070; 10 -> 251.3 / 249.04 > 1, clamped to 1.
    expectVec(renderOnePixel(glowingWall({1.0f, 0.5f, 10.0f}, ToneMap::Aces)),
              {0.8037975f, 0.6163070f, 1.0f});
}

TEST_P(ToneMapping, PbrNeutral) {
    // (0.5, 0.5, 0.5): m = 0.5 >= 0.08, offset 0.04, peak 0.46 < 0.76: 0.46.
    expectVec(renderOnePixel(glowingWall(vec3(0.5f), ToneMap::PbrNeutral)), vec3(0.46f));
    // (2, 1, 0.02): m = 0.02, offset = 0.02 - 6.25 * 0.0004 = 0.0175, c = (1.9825, 0.9825,
    // 0.0025), peak 1.9825, newPeak = 1 - 0.0576 / 1.4625 = 0.9606154, c *= newPeak / peak,
    // s = 1 - 1 / (0.15 (1.9825 - 0.9606154) + 1) = 0.1329099, (1 - s) c + s newPeak =
    // (0.9606154, 0.5404691, 0.1287257).
    expectVec(renderOnePixel(glowingWall({2.0f, 1.0f, 0.02f}, ToneMap::PbrNeutral)),
              {0.9606154f, 0.5404691f, 0.1287257f}, 1e-5f);
}

TEST_P(ToneMapping, ExposureScalesByPowersOfTwo) {
    // c * 2^exposure before the tone map: 0.25 at +1 stop is 0.5, at -1 stop 0.125.
    expectVec(renderOnePixel(glowingWall(vec3(0.25f), ToneMap::Clamp, 1.0f)), vec3(0.5f));
    expectVec(renderOnePixel(glowingWall(vec3(0.25f), ToneMap::Clamp, -1.0f)), vec3(0.125f));
    expectVec(renderOnePixel(glowingWall(vec3(0.75f), ToneMap::Clamp, 1.0f)), vec3(1.0f));
}

TEST_P(ToneMapping, SamplesAreToneMappedBeforeTheyAreAveraged) {
    // Half of a 2x2-sample pixel sees a wall glowing 3, half the black background: with
    // Reinhard each lit sample is 0.75, so the pixel is 0.375 (not 1.5 / 2.5 = 0.6).
    Scene scene = glowingWall(vec3(3.0f), ToneMap::Reinhard);
    scene.samples = 4;
    scene.camera.position = {0.0f, 0.0f, 5.0f};
    scene.planes.clear();
    // The triangle covers x < 0 of the view (the left column of samples) only.
    scene.triangles.push_back({{vec3(-50, -50, 0), vec3(0, -50, 0), vec3(0, 50, 0)}, {}, 0});
    scene.triangles.push_back({{vec3(-50, -50, 0), vec3(0, 50, 0), vec3(-50, 50, 0)}, {}, 0});
    expectVec(renderOnePixel(scene), vec3(0.375f));
}

}  // namespace
}  // namespace umbra
