// shading.md §3a (texture transforms, nearest filtering, linear data textures), §3b (normal,
// occlusion and metallic-roughness maps) and §8 (glTF materials derived at the hit), on both
// backends, against values worked out here from the formulas.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pack/pack.h"
#include "scene/scene.h"
#include "support/both_backends.h"

namespace umbra {
namespace {

using test::expectVec;

// A 1x1 texture of one RGBA8 texel.
TextureImage oneTexel(std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a = 255) {
    TextureImage image;
    image.name = "texel";
    image.width = 1;
    image.height = 1;
    image.rgba = {r, g, b, a};
    return image;
}

// A glTF metallic-roughness material (§8) with base colour `base`.
Material metallicRoughness(vec3 base, float metallic, float roughness) {
    Material m;
    m.diffuse = base;
    m.ambient = base;
    m.metallicRoughness = MetallicRoughness{metallic, roughness, 0.0f};
    m.model = ShadingModel::Blinn;
    m.fresnel = true;
    return m;
}

// The texture `image` as the scene's next texture, read by `reference`.
TextureReference addTexture(Scene& scene, const TextureImage& image,
                            Filter filter = Filter::Linear) {
    scene.images.push_back(image);
    scene.textures.push_back(Texture{static_cast<int>(scene.images.size()) - 1, Wrap::Repeat,
                                     Wrap::Repeat, filter});
    TextureReference reference;
    reference.texture = static_cast<int>(scene.textures.size()) - 1;
    return reference;
}

// The one-pixel camera's ray meets this triangle at the origin, at barycentrics (0.5, 0.5):
// corners (-1, -1), (1, -1), (-1, 1) in z = 0, facing +z, with uvs `uv`.
Triangle quadCorner(std::array<vec2, 3> uv) {
    Triangle t{{vec3(-1, -1, 0), vec3(1, -1, 0), vec3(-1, 1, 0)}, std::nullopt, 0};
    t.texcoords[0] = uv;
    return t;
}

// u grows along +x, v along -y (glTF: v = 0 at the top of the image).
constexpr std::array<vec2, 3> kUpright = {vec2(0, 1), vec2(1, 1), vec2(0, 0)};
// The same with u mirrored: it grows along -x.
constexpr std::array<vec2, 3> kMirrored = {vec2(1, 1), vec2(0, 1), vec2(1, 0)};

class MaterialMaps : public test::BothBackends {
protected:
    // The shading normal at the origin of a triangle whose material's normal map is one
    // texel (255, 128, 255): n = (1, 1/255, 1) before the scale, 45° from N about the tangent.
    vec3 mappedNormal(Triangle triangle, float scale = 1.0f) const {
        Scene scene = test::onePixelScene();
        Material m = test::material(vec3(0.5f));
        m.normalTexture = addTexture(scene, oneTexel(255, 128, 255));
        m.normalScale = scale;
        scene.materials.push_back(m);
        scene.triangles.push_back(triangle);
        return 2.0f * render(scene, Aov::Normal).at(0, 0) - 1.0f;
    }
};
UMBRA_ON_BOTH_BACKENDS(MaterialMaps);

const float kOneStep = 2.0f * 128.0f / 255.0f - 1.0f;  // 1/255, the texel's green

// ---- §3b: normal maps ----------------------------------------------------------------------

TEST_P(MaterialMaps, NormalMapTiltsNTowardsTheTangentDerivedFromTheUvs) {
    // T = +x (u grows along x), B' = +y (towards -v): N = normalize(1, 1/255, 1), 45°.
    const vec3 n = mappedNormal(quadCorner(kUpright));
    expectVec(n, glm::normalize(vec3(1.0f, kOneStep, 1.0f)), 1e-5f);
    EXPECT_NEAR(std::acos(n.z), std::numbers::pi / 4.0, 1e-3);
}

TEST_P(MaterialMaps, MirroredUvsFlipTheTangentButNotTheBitangent) {
    // u grows along -x: T = -x and w = -1, so B' = -cross(N, T) = +y still.
    expectVec(mappedNormal(quadCorner(kMirrored)),
              glm::normalize(vec3(-1.0f, kOneStep, 1.0f)), 1e-5f);
}

TEST_P(MaterialMaps, GltfTangentsAreUsedWhenTheTriangleHasThem) {
    // TANGENT along +y with w = 1: B' = cross(z, y) = -x, whatever the uvs say.
    Triangle t = quadCorner(kUpright);
    t.tangents = std::array{vec4(0, 1, 0, 1), vec4(0, 1, 0, 1), vec4(0, 1, 0, 1)};
    expectVec(mappedNormal(t), glm::normalize(vec3(-kOneStep, 1.0f, 1.0f)), 1e-5f);
    // w = -1 (the first corner's) turns B' to +x.
    t.tangents = std::array{vec4(0, 1, 0, -1), vec4(0, 1, 0, 1), vec4(0, 1, 0, 1)};
    expectVec(mappedNormal(t), glm::normalize(vec3(kOneStep, 1.0f, 1.0f)), 1e-5f);
}

TEST_P(MaterialMaps, NormalScaleScalesTheTextureNormalsXAndY) {
    expectVec(mappedNormal(quadCorner(kUpright), 0.5f),
              glm::normalize(vec3(0.5f, 0.5f * kOneStep, 1.0f)), 1e-5f);
}

TEST_P(MaterialMaps, NoNormalMappingWhereTheUvsHaveNoArea) {
    expectVec(mappedNormal(quadCorner({vec2(0.5f), vec2(0.5f), vec2(0.5f)})), vec3(0, 0, 1),
              1e-6f);
}

// ---- §3b, §8: occlusion and metallic-roughness ----------------------------------------------

TEST_P(MaterialMaps, OcclusionDarkensTheAmbientTermByItsLinearRedChannel) {
    Scene scene = test::onePixelScene();
    scene.ambient = vec3(1.0f);
    Material m = metallicRoughness(vec3(0.5f), 0.0f, 1.0f);
    m.occlusionTexture = addTexture(scene, oneTexel(128, 0, 0));  // 128 / 255, not sRGB 0.216
    m.occlusionStrength = 0.5f;
    scene.materials.push_back(m);
    scene.triangles.push_back(quadCorner(kUpright));
    const float expected = 0.5f * (1.0f + 0.5f * (128.0f / 255.0f - 1.0f));
    expectVec(renderOnePixel(scene), vec3(expected), 1e-6f);
}

TEST_P(MaterialMaps, MetallicIsBlueAndRoughnessIsGreenOfTheirTexture) {
    // Head-on, F = F0 = k_r: the pixel is A_L A_M + k_r * background, with metallic 0.2
    // (51 / 255) and roughness 128 / 255, both linear.
    Scene scene = test::onePixelScene();
    scene.ambient = vec3(1.0f);
    scene.background = vec3(1.0f);
    scene.maxDepth = 1;
    Material m = metallicRoughness(vec3(0.5f), 1.0f, 1.0f);
    m.metallicRoughnessTexture = addTexture(scene, oneTexel(0, 128, 51));
    scene.materials.push_back(m);
    scene.triangles.push_back(quadCorner(kUpright));
    const double metallic = 51.0 / 255.0;
    const double roughness = 128.0 / 255.0;
    const double diffuse = 0.5 * (1.0 - metallic);
    const double specular = 0.04 * (1.0 - metallic) + 0.5 * metallic;
    const double reflected = specular * (1.0 - roughness) * (1.0 - roughness);
    expectVec(renderOnePixel(scene), vec3(static_cast<float>(diffuse + reflected)), 1e-6f);
}

TEST_P(MaterialMaps, MetalsHaveNoDiffuseColour) {
    Scene scene = test::onePixelScene();
    scene.ambient = vec3(1.0f);
    scene.materials.push_back(metallicRoughness(vec3(0.9f, 0.5f, 0.1f), 1.0f, 1.0f));
    scene.triangles.push_back(quadCorner(kUpright));
    expectVec(renderOnePixel(scene), vec3(0.0f), 0.0f);
}

TEST_P(MaterialMaps, UnlitGltfMaterialIsItsBaseColour) {
    Scene scene = test::onePixelScene();
    scene.ambient = vec3(1.0f);
    scene.lights.push_back(test::directionalLight({0, 0, -1}));
    Material m = metallicRoughness(vec3(0.2f, 0.4f, 0.6f), 1.0f, 0.0f);
    m.unlit = true;
    scene.materials.push_back(m);
    scene.triangles.push_back(quadCorner(kUpright));
    expectVec(renderOnePixel(scene), {0.2f, 0.4f, 0.6f}, 0.0f);
}

// A floor at z = 0 lit from (1, 0, 1), and a pane of material 1 in x = 0.5 that crosses the
// shadow ray but not the camera ray. The floor's colour is diffuse 1 · dStr · T.
Scene floorAndPane() {
    Scene scene = test::onePixelScene();
    scene.maxDepth = 0;
    scene.lights.push_back(test::directionalLight({-1, 0, -1}));
    scene.materials.push_back(test::material(vec3(1.0f)));
    scene.planes.push_back(test::facingPlane());
    scene.triangles.push_back(
        {{vec3(0.5f, -2, -1), vec3(0.5f, 2, -1), vec3(0.5f, 0, 3)}, std::nullopt, 1});
    return scene;
}
const float kShadowRayDStr = 1.0f / std::sqrt(2.0f);

// A glTF glass of base colour (1, 0.5, 0.25), transmission 1 and metallic 0.
Material glass() {
    Material glass = metallicRoughness(vec3(1.0f, 0.5f, 0.25f), 0.0f, 1.0f);
    glass.metallicRoughness->transmission = 1.0f;
    return glass;
}

TEST_P(MaterialMaps, TransmissionLetsTheBaseColourThroughToTheShadow) {
    // T = k_t = base * transmission * (1 - metallic).
    Scene scene = floorAndPane();
    scene.materials.push_back(glass());
    expectVec(renderOnePixel(scene), vec3(1.0f, 0.5f, 0.25f) * kShadowRayDStr, 1e-6f);
    scene.materials[1].metallicRoughness->transmission = 0.0f;  // opaque: the floor is in shadow
    expectVec(renderOnePixel(scene), vec3(0.0f), 0.0f);
}

// The same pane's textures: what a shadow ray samples at a translucent surface. The shader
// leaves that sampling out of a scene where no translucent material has a texture
// (kSceneTranslucentTextures), so these check that a scene with one keeps it.
TEST_P(MaterialMaps, TexturesOfATransmissivePaneTintItsShadow) {
    Scene scene = floorAndPane();
    Material textured = glass();
    textured.diffuseTexture = addTexture(scene, oneTexel(255, 0, 255));  // sRGB: (1, 0, 1)
    textured.transmissionTexture = addTexture(scene, oneTexel(51, 255, 255));  // red: 0.2
    scene.materials.push_back(textured);
    // T = base * texel * transmission * red * (1 - metallic).
    expectVec(renderOnePixel(scene), vec3(0.2f, 0.0f, 0.05f) * kShadowRayDStr, 1e-6f);
}

TEST_P(MaterialMaps, ABlendedPanesTextureAlphaLetsLightThroughToItsShadow) {
    Scene scene = floorAndPane();
    Material pane = test::material(vec3(1.0f));
    pane.alphaMode = AlphaMode::Blend;
    pane.diffuseTexture = addTexture(scene, oneTexel(255, 255, 255, 51));  // α 0.2
    scene.materials.push_back(pane);
    // τ = (1 - α) + α k_t, with k_t = 0.
    expectVec(renderOnePixel(scene), vec3(0.8f * kShadowRayDStr), 1e-6f);
}

// ---- §3a: texture transforms and nearest filtering -----------------------------------------

using test::fourColours;
const vec3 kRed(1, 0, 0), kGreen(0, 1, 0), kBlue(0, 0, 1), kWhite(1, 1, 1);

// What the camera ray sees of a triangle whose corners all have uv (set 0) and `uv1` (set
// 1): the base colour texel through `transform` (ambient 1 x ambient colour 1 x texel).
class TextureTransforms : public test::BothBackends {
protected:
    vec3 sample(vec2 uv, TextureTransform transform, Filter filter = Filter::Linear,
                int texCoord = 0, vec2 uv1 = vec2(0.0f)) const {
        Scene scene = test::onePixelScene();
        scene.ambient = vec3(1.0f);
        Material m = test::material(vec3(0.0f));
        m.ambient = vec3(1.0f);
        m.diffuseTexture = addTexture(scene, fourColours(), filter);
        m.diffuseTexture.transform = transform;
        m.diffuseTexture.texCoord = texCoord;
        scene.materials.push_back(m);
        Triangle t{{vec3(-1, -1, 0), vec3(1, -1, 0), vec3(0, 1, 0)}, std::nullopt, 0};
        t.texcoords[0] = std::array{uv, uv, uv};
        t.texcoords[1] = std::array{uv1, uv1, uv1};
        scene.triangles.push_back(t);
        return renderOnePixel(scene);
    }
};
UMBRA_ON_BOTH_BACKENDS(TextureTransforms);

constexpr float kEps = 1e-4f;  // interpolating three equal corners may move uv by an ulp

TEST_P(TextureTransforms, OffsetMovesTheCoordinates) {
    expectVec(sample({0.25f, 0.25f}, {}), kRed, kEps);
    expectVec(sample({0.25f, 0.25f}, {{0.5f, 0.0f}, 0.0f, {1.0f, 1.0f}}), kGreen, kEps);
    expectVec(sample({0.25f, 0.25f}, {{0.0f, 0.5f}, 0.0f, {1.0f, 1.0f}}), kBlue, kEps);
}

TEST_P(TextureTransforms, RotationTurnsUvClockwiseOnTheImage) {
    // r = π/2: u' = v, v' = -u; (0.25, 0.75) reads (0.75, -0.25) = (0.75, 0.75): white.
    const float quarter = static_cast<float>(std::numbers::pi / 2.0);
    expectVec(sample({0.25f, 0.75f}, {}), kBlue, kEps);
    expectVec(sample({0.25f, 0.75f}, {{0.0f, 0.0f}, quarter, {1.0f, 1.0f}}), kWhite, kEps);
    // (0.75, 0.25) reads (0.25, -0.75) = (0.25, 0.25): red.
    expectVec(sample({0.75f, 0.25f}, {{0.0f, 0.0f}, quarter, {1.0f, 1.0f}}), kRed, kEps);
}

TEST_P(TextureTransforms, ScaleStretchesEachAxis) {
    expectVec(sample({0.375f, 0.25f}, {{0.0f, 0.0f}, 0.0f, {2.0f, 1.0f}}), kGreen, kEps);
    expectVec(sample({0.25f, 0.375f}, {{0.0f, 0.0f}, 0.0f, {1.0f, 2.0f}}), kBlue, kEps);
}

TEST_P(TextureTransforms, AllThreeComposeAsTheFormulaSays) {
    // u' = cos(r) sx u + sin(r) sy v + ox, v' = -sin(r) sx u + cos(r) sy v + oy with r = π,
    // s = (0.5, 2), o = (0.5, 1): (0.5, 0.375) reads (0.25, 0.25): red.
    const float half = static_cast<float>(std::numbers::pi);
    expectVec(sample({0.5f, 0.375f}, {{0.5f, 1.0f}, half, {0.5f, 2.0f}}), kRed, kEps);
    expectVec(sample({-0.5f, 0.375f}, {{0.5f, 1.0f}, half, {0.5f, 2.0f}}), kGreen, kEps);
}

TEST_P(TextureTransforms, AReferenceReadsItsOwnCoordinateSet) {
    expectVec(sample({0.25f, 0.25f}, {}, Filter::Linear, 1, {0.75f, 0.75f}), kWhite, kEps);
}

TEST_P(TextureTransforms, NearestTakesTheTexelAroundTheCoordinateLinearBlends) {
    // u = 0.49 is just left of the texel edge at 0.5: red; bilinear mixes 0.48 / 0.52 ... of
    // red and green (x = 0.49 * 2 - 0.5 = 0.48).
    expectVec(sample({0.49f, 0.25f}, {}, Filter::Nearest), kRed, kEps);
    expectVec(sample({0.51f, 0.25f}, {}, Filter::Nearest), kGreen, kEps);
    expectVec(sample({0.49f, 0.25f}, {}, Filter::Linear), {0.52f, 0.48f, 0.0f}, kEps);
    // Wrapping applies to the nearest texel too.
    expectVec(sample({1.9f, -0.1f}, {}, Filter::Nearest), kWhite, kEps);
}

// One scene with a nearest and a bilinear texture: the shader keeps both filters and picks
// each texture's at run time. A half-strength ambient reads the nearest texture (red at
// u = 0.49), a half-strength emissive the bilinear one (0.52 red, 0.48 green).
TEST_P(TextureTransforms, NearestAndBilinearTexturesInOneScene) {
    Scene scene = test::onePixelScene();
    scene.ambient = vec3(1.0f);
    Material m = test::material(vec3(0.0f));
    m.ambient = vec3(0.5f);
    m.diffuseTexture = addTexture(scene, fourColours(), Filter::Nearest);
    m.emissive = vec3(0.5f);
    m.emissiveTexture = addTexture(scene, fourColours(), Filter::Linear);
    scene.materials.push_back(m);
    const vec2 uv(0.49f, 0.25f);
    Triangle t{{vec3(-1, -1, 0), vec3(1, -1, 0), vec3(0, 1, 0)}, std::nullopt, 0};
    t.texcoords[0] = std::array{uv, uv, uv};
    scene.triangles.push_back(t);
    expectVec(renderOnePixel(scene), {0.5f + 0.26f, 0.24f, 0.0f}, kEps);
}

// ---- §8 through the glTF loader -----------------------------------------------------------

// A glTF file of one triangle in z = 0 facing +z around the origin, without a material (so
// glTF's default: white metal, roughness 1), a camera at (0, 0, 5) looking along -z, and a
// point light of `candela` cd at (0, 0, d): loaded as a glTF on its own, one pixel and one
// sample, no tone map.
Scene gltfWithPointLight(float candela, float d) {
    namespace fs = std::filesystem;
    const fs::path folder = fs::temp_directory_path() /
                            ("umbra-material-maps-" + std::to_string(getpid()));
    fs::create_directories(folder);
    const float positions[] = {-1, -1, 0, 1, -1, 0, 0, 1, 0};
    std::ofstream(folder / "tri.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(positions), sizeof positions);
    std::ofstream(folder / "lit.gltf")
        << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1,2]}],)"
        << R"("nodes":[{"mesh":0},{"camera":0,"translation":[0,0,5]},)"
        << R"({"translation":[0,0,)" << d << R"(],"extensions":{"KHR_lights_punctual":{"light":0}}}],)"
        << R"("cameras":[{"type":"perspective","perspective":{"yfov":0.5,"znear":0.1}}],)"
        << R"("extensionsUsed":["KHR_lights_punctual"],)"
        << R"("extensions":{"KHR_lights_punctual":{"lights":[{"type":"point","intensity":)"
        << candela << R"(}]}},)"
        << R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
        << R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",)"
        << R"("min":[-1,-1,0],"max":[1,1,0]}],)"
        << R"("bufferViews":[{"buffer":0,"byteLength":36}],)"
        << R"("buffers":[{"uri":"tri.bin","byteLength":36}]})";
    Scene scene = loadScene(folder / "lit.gltf", [](const std::string&) {});
    fs::remove_all(folder);
    scene.camera.width = 1;
    scene.camera.height = 1;
    scene.samples = 1;  // the one ray through the pixel's centre, along -z
    scene.toneMap = ToneMap::None;
    return scene;
}

class GltfLighting : public test::BothBackends {};
UMBRA_ON_BOTH_BACKENDS(GltfLighting);

TEST_P(GltfLighting, ACandelaPointLightIsDividedByPiAndFallsOffWithDistanceSquared) {
    // Head-on, H = N: the default material's highlight is S_L ⊗ S_M = I/π ⊗ 1 at 1/d², and
    // as a metal it has no diffuse or ambient term (D_M = A_M = 0) and, fully rough, no
    // reflection.
    for (const float d : {2.0f, 4.0f}) {
        const Scene scene = gltfWithPointLight(10.0f, d);
        ASSERT_EQ(scene.lights.size(), 1u);
        const double expected = 10.0 / std::numbers::pi / (d * d);
        expectVec(renderOnePixel(scene), vec3(static_cast<float>(expected)), 1e-6f);
    }
}

}  // namespace
}  // namespace umbra
