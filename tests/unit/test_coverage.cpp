// shading.md §2a (single-sided surfaces, alpha coverage) and §4 (coloured shadow
// transmittance): known answers on both backends, each derived in its comment. The camera
// ray starts at (0, 0, 5) and goes along -z (test::onePixelScene).
#include <algorithm>
#include <array>
#include <utility>

#include <gtest/gtest.h>

#include "support/both_backends.h"

namespace umbra {
namespace {

using test::expectVec;
using test::glowing;
using test::material;

class Coverage : public test::BothBackends {};
class ShadowTransmittance : public test::BothBackends {};
UMBRA_ON_BOTH_BACKENDS(Coverage);
UMBRA_ON_BOTH_BACKENDS(ShadowTransmittance);

const vec3 kRed(1, 0, 0), kBlue(0, 0, 1);

// A red glowing triangle at z = 0 around the camera ray (counter-clockwise seen from the
// camera, or clockwise with `reversed`) in front of a blue glowing wall at z = -1.
Scene triangleOverWall(const Material& front, bool reversed = false) {
    Scene scene = test::onePixelScene();
    scene.materials.push_back(front);
    scene.materials.push_back(glowing(kBlue));
    Triangle triangle{{vec3(-1, -1, 0), vec3(1, -1, 0), vec3(0, 1, 0)}, std::nullopt, 0};
    if (reversed) std::swap(triangle.vertices[1], triangle.vertices[2]);
    scene.triangles.push_back(triangle);
    scene.planes.push_back({vec3(0, 0, -1), vec3(0, 0, 1), 1});
    return scene;
}

TEST_P(Coverage, SingleSidedTriangleIsSeenFromTheFrontOnly) {
    Material m = glowing(kRed);
    m.doubleSided = false;
    expectVec(renderOnePixel(triangleOverWall(m)), kRed);
    expectVec(renderOnePixel(triangleOverWall(m, true)), kBlue);  // its back: not hit
    m.doubleSided = true;
    expectVec(renderOnePixel(triangleOverWall(m, true)), kRed);  // v1: every side is hit
    // The AOVs see what the colour sees (cli.md): the wall, primitive 0 (planes first).
    m.doubleSided = false;
    EXPECT_EQ(render(triangleOverWall(m, true), Aov::Primitive).at(0, 0), vec3(0.0f));
    EXPECT_EQ(render(triangleOverWall(m, true), Aov::Depth).at(0, 0), vec3(6.0f));
}

TEST_P(Coverage, MaskedTriangleAboveAndBelowTheCutoff) {
    Material m = glowing(kRed);
    m.alphaMode = AlphaMode::Mask;
    m.alphaCutoff = 0.5f;
    m.alpha = 0.51f;  // >= cutoff: hit, with α = 1 (no blending)
    expectVec(renderOnePixel(triangleOverWall(m)), kRed);
    m.alpha = 0.49f;  // < cutoff: the ray goes on as if the triangle were not there
    expectVec(renderOnePixel(triangleOverWall(m)), kBlue);
    m.alphaMode = AlphaMode::Opaque;  // opaque: α = 1 whatever alpha says
    expectVec(renderOnePixel(triangleOverWall(m)), kRed);
}

// A plane's tests are specialized apart from the other primitives' (kSceneMaskedPlanes): a
// masked plane in front of an opaque triangle is still tested.
TEST_P(Coverage, MaskedPlaneInFrontOfAnOpaqueTriangle) {
    Scene scene = test::onePixelScene();
    Material masked = glowing(kRed);
    masked.alphaMode = AlphaMode::Mask;
    masked.alphaCutoff = 0.5f;
    masked.alpha = 0.49f;
    scene.materials.push_back(masked);
    scene.materials.push_back(glowing(kBlue));
    scene.planes.push_back(test::facingPlane());
    scene.triangles.push_back({{vec3(-1, -1, -1), vec3(1, -1, -1), vec3(0, 1, -1)}, {}, 1});
    expectVec(renderOnePixel(scene), kBlue);  // below its cutoff: not there
    scene.materials[0].alpha = 0.51f;
    expectVec(renderOnePixel(scene), kRed);
}

TEST_P(Coverage, VertexAndTextureAlphaMultiplyTheMaterialAlpha) {
    // α = alpha * Cv.a * texel.a = 0.8 * 0.75 * (128 / 255) = 0.3012 for a 1x1 texture whose
    // alpha is 128. Cutoff 0.3: hit; cutoff 0.31: not.
    Material m = glowing(kRed);
    m.alphaMode = AlphaMode::Mask;
    m.alpha = 0.8f;
    m.diffuseTexture.texture = 0;
    Scene scene = triangleOverWall(m);
    scene.images.push_back(TextureImage{"alpha", 1, 1, {255, 255, 255, 128}});
    scene.textures.push_back(Texture{0});
    scene.triangles[0].texcoords[0] = std::array{vec2(0.5f), vec2(0.5f), vec2(0.5f)};
    scene.triangles[0].alphas = std::array{0.75f, 0.75f, 0.75f};
    scene.materials[0].alphaCutoff = 0.3f;
    expectVec(renderOnePixel(scene), kRed);
    scene.materials[0].alphaCutoff = 0.31f;
    expectVec(renderOnePixel(scene), kBlue);
}

TEST_P(Coverage, BlendedTriangleMixesWithWhatIsBehind) {
    // α = 0.5 * (vertex alpha 0.5) = 0.25: c = 0.25 red + 0.75 blue.
    Material m = glowing(kRed);
    m.alphaMode = AlphaMode::Blend;
    m.alpha = 0.5f;
    Scene scene = triangleOverWall(m);
    scene.triangles[0].alphas = std::array{0.5f, 0.5f, 0.5f};
    expectVec(renderOnePixel(scene), {0.25f, 0.0f, 0.75f});
}

// A white floor z = 0 facing the camera, lit by a point light at (4, 0, 4) whose shadow
// ray from the origin passes through two small panes at x = 1 and x = 2 (off the camera
// ray). L = (1, 0, 1) / √2, so an unshadowed floor is dStr = 0.7071068 (diffuse 1, no
// attenuation, no specular).
Scene floorUnderPanes(const Material& first, const Material& second) {
    Scene scene = test::onePixelScene();
    scene.materials.push_back(material(vec3(1.0f)));
    scene.materials.push_back(first);
    scene.materials.push_back(second);
    scene.planes.push_back(test::facingPlane());
    scene.lights.push_back(test::pointLight({4, 0, 4}, vec3(1.0f), vec3(0.0f)));
    // Each pane contains the point (x, 0, x) of the shadow ray.
    scene.triangles.push_back({{vec3(1, -1, 0.5f), vec3(1, 1, 0.5f), vec3(1, 0, 1.8f)}, {}, 1});
    scene.triangles.push_back({{vec3(2, -1, 1.5f), vec3(2, 1, 1.5f), vec3(2, 0, 2.8f)}, {}, 2});
    return scene;
}

Material pane(vec3 transmissive) {
    Material m = material(vec3(0.0f));
    m.transmissive = transmissive;
    return m;
}

constexpr float kCos45 = 0.70710678f;

TEST_P(ShadowTransmittance, TwoColouredPanesMultiply) {
    // T = (1, 0.5, 0.25) ⊗ (0.5, 1, 1) = (0.5, 0.5, 0.25); c = T ⊗ dStr.
    const Scene scene = floorUnderPanes(pane({1.0f, 0.5f, 0.25f}), pane({0.5f, 1.0f, 1.0f}));
    expectVec(renderOnePixel(scene), kCos45 * vec3(0.5f, 0.5f, 0.25f), 1e-6f);
    // cli.md --aov shadow: the mean of T's channels, (0.5 + 0.5 + 0.25) / 3.
    EXPECT_NEAR(render(scene, Aov::Shadow).at(0, 0).x, 1.25f / 3.0f, 1e-6f);
}

TEST_P(ShadowTransmittance, BlendedPaneLetsThroughWhatItDoesNotCover) {
    // τ = (1 - α) + α k_t: α = 0.25, k_t = 0 gives 0.75; an opaque pane gives 0 (v1).
    Material half = material(vec3(0.0f));
    half.alphaMode = AlphaMode::Blend;
    half.alpha = 0.25f;
    expectVec(renderOnePixel(floorUnderPanes(half, pane(vec3(1.0f)))), vec3(kCos45 * 0.75f),
              1e-6f);
    expectVec(renderOnePixel(floorUnderPanes(material(vec3(0.0f)), pane(vec3(1.0f)))),
              vec3(0.0f));
}

// A plane is met as a pane is, its tests specialized apart from the triangles'
// (kSceneTranslucentPlanes): the plane x = 1 crosses the shadow ray, not the camera ray.
TEST_P(ShadowTransmittance, ATranslucentPlaneIsMetAsAPaneIs) {
    Material half = material(vec3(0.0f));
    half.alphaMode = AlphaMode::Blend;
    half.alpha = 0.25f;
    Scene scene = floorUnderPanes(material(vec3(0.0f)), pane(vec3(1.0f)));
    scene.triangles.clear();
    scene.materials[1] = half;
    scene.planes.push_back({vec3(1, 0, 0), vec3(1, 0, 0), 1});
    expectVec(renderOnePixel(scene), vec3(kCos45 * 0.75f), 1e-6f);
}

TEST_P(ShadowTransmittance, MaskedOutAndBackFacingPanesAreNotMet) {
    // The first pane is masked out; the second is single-sided and opaque. Its winding
    // (2,-1,1.5), (2,1,1.5), (2,0,2.8) gives Ng = +x, the shadow ray's own direction: the ray
    // meets its back, so it is not met and the floor is lit. Wound the other way it blocks.
    Material masked = pane(vec3(0.0f));
    masked.alphaMode = AlphaMode::Mask;
    masked.alpha = 0.1f;
    Material singleSided = pane(vec3(0.0f));
    singleSided.doubleSided = false;
    Scene scene = floorUnderPanes(masked, singleSided);
    expectVec(renderOnePixel(scene), vec3(kCos45, kCos45, kCos45), 1e-6f);
    std::swap(scene.triangles[1].vertices[1], scene.triangles[1].vertices[2]);
    expectVec(renderOnePixel(scene), vec3(0.0f));
}

TEST_P(ShadowTransmittance, GlassSphereIsMetAtBothRoots) {
    // A sphere of k_t = 0.5 between the floor point and the light: the shadow ray enters
    // and leaves it, T = 0.5 * 0.5 = 0.25.
    Scene scene = test::onePixelScene();
    scene.materials.push_back(material(vec3(1.0f)));
    scene.materials.push_back(pane(vec3(0.5f)));
    scene.planes.push_back(test::facingPlane());
    scene.lights.push_back(test::pointLight({4, 0, 4}, vec3(1.0f), vec3(0.0f)));
    scene.spheres.push_back({vec3(2, 0, 2), 0.5f, 1});
    expectVec(renderOnePixel(scene), vec3(kCos45 * 0.25f), 1e-6f);
}

}  // namespace
}  // namespace umbra
