// PackedScene (DESIGN.md): what pack() puts where, so both backends read the same numbers.
#include <cmath>

#include <gtest/gtest.h>

#include "pack/pack.h"
#include "support/scene_builders.h"

namespace umbra {
namespace {

TEST(Pack, CameraBasisAndTangentOfHalfTheFieldOfView) {
    Scene scene;
    scene.camera.position = {0, 0, 5};
    scene.camera.target = {0, 0, 0};
    scene.camera.up = {0, 2, 0};  // need not be unit length
    scene.camera.fov = 90.0f;
    scene.camera.width = 320;
    scene.camera.height = 200;
    scene.samples = 9;
    const gpu::SceneUniforms u = pack(scene).uniforms;
    EXPECT_EQ(u.cameraForward, glm::vec4(0, 0, -1, 0));
    EXPECT_EQ(u.cameraRight, glm::vec4(1, 0, 0, 0));
    EXPECT_EQ(u.cameraUp, glm::vec4(0, 1, 0, 0));
    EXPECT_NEAR(u.cameraPosition.w, 1.0f, 1e-6f);  // tan 45°
    EXPECT_EQ(u.image, glm::ivec4(320, 200, 3, gpu::kProjectionPerspective));
}

TEST(Pack, OrthographicKeepsHalfTheHeight) {
    Scene scene;
    scene.camera.projection = Projection::Orthographic;
    scene.camera.orthoHeight = 6.0f;
    const gpu::SceneUniforms u = pack(scene).uniforms;
    EXPECT_EQ(u.cameraPosition.w, 3.0f);
    EXPECT_EQ(u.image.w, gpu::kProjectionOrthographic);
}

TEST(Pack, CountsBackgroundAmbientAndBias) {
    Scene scene;
    scene.background = {0.1f, 0.2f, 0.3f};
    scene.ambient = {0.4f, 0.5f, 0.6f};
    scene.shadowBias = 0.25f;
    scene.materials.push_back(test::material(vec3(1.0f)));
    scene.spheres.push_back({vec3(1, 2, 3), 4.0f, 0});
    scene.spheres.push_back({vec3(0.0f), 1.0f, 0});
    scene.planes.push_back({vec3(0.0f), vec3(0, 1, 0), 0});
    scene.lights.push_back(test::pointLight(vec3(0.0f)));
    const PackedScene packed = pack(scene);
    EXPECT_EQ(packed.uniforms.counts, glm::ivec4(2, 1, 0, 1));
    EXPECT_EQ(packed.uniforms.background, glm::vec4(0.1f, 0.2f, 0.3f, 0.0f));
    EXPECT_EQ(packed.uniforms.ambient, glm::vec4(0.4f, 0.5f, 0.6f, 0.25f));
    EXPECT_EQ(packed.spheres[0].centerRadius, glm::vec4(1, 2, 3, 4));
}

TEST(Pack, PlaneNormalsStayAsGivenAndLightDirectionsAreNormalized) {
    Scene scene;
    scene.materials.resize(3);
    scene.planes.push_back({vec3(0.0f), vec3(0, 0, 3), 2});
    Light light = test::directionalLight({0, -4, 0});
    scene.lights.push_back(light);
    const PackedScene packed = pack(scene);
    EXPECT_EQ(packed.planes[0].normal, glm::vec4(0, 0, 3, 0));  // shading.md §2: n as given
    EXPECT_EQ(packed.planes[0].info.x, 2);
    EXPECT_EQ(packed.lights[0].direction, glm::vec4(0, -1, 0, 0));
    EXPECT_EQ(packed.lights[0].info.x, gpu::kLightDirectional);
}

TEST(Pack, SpotConesAreCosinesAndRangeZeroMeansNone) {
    Scene scene;
    Light spot = test::pointLight(vec3(0.0f));
    spot.type = LightType::Spot;
    spot.innerAngle = 60.0f;
    spot.outerAngle = 90.0f;
    spot.attenuation = {0.0f, 0.0f, 1.0f};
    scene.lights.push_back(spot);
    Light ranged = test::pointLight(vec3(0.0f));
    ranged.range = 7.0f;
    scene.lights.push_back(ranged);
    const PackedScene packed = pack(scene);
    EXPECT_NEAR(packed.lights[0].cone.x, 0.5f, 1e-6f);
    EXPECT_NEAR(packed.lights[0].cone.y, 0.0f, 1e-6f);
    EXPECT_EQ(packed.lights[0].attenuation, glm::vec4(0, 0, 1, 0));
    EXPECT_EQ(packed.lights[0].info.x, gpu::kLightSpot);
    EXPECT_EQ(packed.lights[1].attenuation, glm::vec4(1, 0, 0, 7));
}

TEST(Pack, MaterialsAndTriangles) {
    Scene scene;
    Material m = test::material({0.1f, 0.2f, 0.3f}, {0.4f, 0.5f, 0.6f}, 32.0f);
    m.ambient = {0.7f, 0.8f, 0.9f};
    m.emissive = {1.0f, 0.0f, 0.5f};
    m.model = ShadingModel::Blinn;
    scene.materials.push_back(m);
    scene.triangles.push_back({{vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)}, {}, 0});
    const std::array<vec3, 3> normals = {vec3(0, 0, 2), vec3(0, 1, 0), vec3(1, 0, 0)};
    scene.triangles.push_back({{vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)}, normals, 0});
    const PackedScene packed = pack(scene);
    EXPECT_EQ(packed.materials[0].specular, glm::vec4(0.4f, 0.5f, 0.6f, 32.0f));
    EXPECT_EQ(packed.materials[0].ambient, glm::vec4(0.7f, 0.8f, 0.9f, 1.0f));  // w: normal scale
    EXPECT_EQ(packed.materials[0].emissive, glm::vec4(1.0f, 0.0f, 0.5f, 0.5f));  // w: alphaCutoff
    EXPECT_EQ(packed.materials[0].info.x, gpu::kModelBlinn);
    EXPECT_EQ(packed.triangles[0].vertex2, glm::vec4(0, 0, 1, 0));
    EXPECT_EQ(packed.triangles[0].info.y, 0);
    EXPECT_EQ(packed.triangles[1].info.y, 1);
    EXPECT_EQ(packed.triangles[1].normal0, glm::vec4(0, 0, 2, 0));  // normalized after
}

TEST(Pack, SecondaryRayMaterials) {
    Scene scene;
    Material mirror = test::material(vec3(0.5f));
    mirror.reflective = vec3(0.9f, 0.8f, 0.7f);
    scene.materials.push_back(mirror);
    Material glass = test::material(vec3(0.0f));
    glass.transmissive = vec3(1.0f);
    glass.ior = 1.5f;
    glass.fresnel = true;  // no reflective: F0 = ((1.5 - 1) / (1.5 + 1))^2 = 0.04
    glass.thin = true;
    scene.materials.push_back(glass);
    Material unlit = test::material(vec3(1.0f));
    unlit.unlit = true;
    unlit.f90 = 0.25f;
    scene.materials.push_back(unlit);
    const PackedScene packed = pack(scene);
    EXPECT_EQ(packed.materials[0].reflective, glm::vec4(0.9f, 0.8f, 0.7f, 1.0f));  // w: f90
    EXPECT_EQ(packed.materials[0].info.z, 0);
    EXPECT_NEAR(packed.materials[1].reflective.x, 0.04f, 1e-7f);
    EXPECT_EQ(packed.materials[1].transmissive, glm::vec4(1.0f, 1.0f, 1.0f, 1.5f));  // w: ior
    EXPECT_EQ(packed.materials[1].info.z, gpu::kMaterialThin | gpu::kMaterialFresnel);
    EXPECT_EQ(packed.materials[2].info.z, gpu::kMaterialUnlit);
    EXPECT_EQ(packed.materials[2].reflective, glm::vec4(0.0f, 0.0f, 0.0f, 0.25f));
}

TEST(Pack, FresnelWithAGivenReflectiveUsesItAsF0) {
    Scene scene;
    Material m = test::material(vec3(0.0f));
    m.reflective = vec3(0.0f);  // given, even as black (shading.md §7)
    m.fresnel = true;
    scene.materials.push_back(m);
    EXPECT_EQ(pack(scene).materials[0].reflective, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
}

TEST(Pack, SurfaceTestsOfEachPrimitiveAndOfTheScene) {
    Scene scene;
    scene.materials.push_back(test::material(vec3(1.0f)));  // 0: opaque, double-sided
    Material singleSided = test::material(vec3(1.0f));
    singleSided.doubleSided = false;
    scene.materials.push_back(singleSided);  // 1
    Material masked = test::material(vec3(1.0f));
    masked.alphaMode = AlphaMode::Mask;
    masked.alpha = 0.25f;
    masked.alphaCutoff = 0.75f;
    scene.materials.push_back(masked);  // 2
    Material glass = test::material(vec3(1.0f));
    glass.transmissive = vec3(0.5f);
    scene.materials.push_back(glass);  // 3
    scene.spheres.push_back({vec3(0.0f), 1.0f, 1});  // spheres are always double-sided
    scene.planes.push_back({vec3(0.0f), vec3(0, 1, 0), 3});
    scene.triangles.push_back({{vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)}, {}, 1});
    const PackedScene packed = pack(scene);
    EXPECT_EQ(packed.spheres[0].info.y, 0);
    EXPECT_EQ(packed.planes[0].info.y, gpu::kSurfaceTranslucent);
    EXPECT_EQ(packed.triangles[0].info.w, gpu::kSurfaceSingleSided);
    EXPECT_EQ(packed.uniforms.tracing.z, gpu::kSurfaceSingleSided | gpu::kSurfaceTranslucent);
    EXPECT_EQ(packed.materials[2].diffuse.w, 0.25f);   // alpha
    EXPECT_EQ(packed.materials[2].emissive.w, 0.75f);  // alphaCutoff
    EXPECT_EQ(packed.materials[2].info.y, gpu::kAlphaMask);

    Scene opaque;
    opaque.materials.push_back(test::material(vec3(1.0f)));
    opaque.spheres.push_back({vec3(0.0f), 1.0f, 0});
    EXPECT_EQ(pack(opaque).uniforms.tracing.z, 0);  // a v1 scene needs no test
}

TEST(Pack, OutputAndDepthSettings) {
    Scene scene;
    scene.exposure = -1.5f;
    scene.toneMap = ToneMap::PbrNeutral;
    scene.maxDepth = 7;
    const PackedScene packed = pack(scene);
    EXPECT_NEAR(packed.uniforms.exposure.x, 0.35355339f, 1e-7f);  // 2^-1.5
    EXPECT_EQ(packed.uniforms.tracing.x, gpu::kToneMapPbrNeutral);
    EXPECT_EQ(packed.uniforms.tracing.y, 7);
    EXPECT_EQ(pack(Scene{}).uniforms.exposure.x, 1.0f);
    EXPECT_EQ(pack(Scene{}).uniforms.tracing.x, gpu::kToneMapClamp);
    EXPECT_EQ(pack(Scene{}).uniforms.tracing.y, 4);
}

// SceneUniforms.tracing.w: whether any hit can have a child ray (shading.md §7).
TEST(Pack, WhetherHitsMaySpawnRays) {
    auto spawns = [](const Material& m, int maxDepth = 4) {
        Scene scene;
        scene.materials.push_back(m);
        scene.maxDepth = maxDepth;
        return pack(scene).uniforms.tracing.w;
    };
    Material plain = test::material(vec3(1.0f));
    EXPECT_EQ(spawns(plain), 0);  // v1
    Material mirror = plain;
    mirror.reflective = vec3(0.5f);
    EXPECT_EQ(spawns(mirror), 1);
    EXPECT_EQ(spawns(mirror, 0), 0);  // no depth left for it
    Material unlit = mirror;
    unlit.unlit = true;
    EXPECT_EQ(spawns(unlit), 0);  // §3: no reflection or transmission rays
    Material grazing = plain;
    grazing.reflective = vec3(0.0f);
    grazing.fresnel = true;  // F0 = 0 still reflects towards f90 = 1 at grazing angles
    EXPECT_EQ(spawns(grazing), 1);
    Material glass = plain;
    glass.transmissive = vec3(1.0f);
    EXPECT_EQ(spawns(glass), 1);
    Material blended = plain;
    blended.alphaMode = AlphaMode::Blend;
    EXPECT_EQ(spawns(blended, 0), 1);  // a blending ray keeps its depth
}

// The kScene* features are what the GPU's shader is specialized for: a bit missing would
// leave out a path the scene takes, one too many only costs time.
TEST(Pack, FeaturesAreWhatTheSceneHolds) {
    Scene scene;
    scene.materials.push_back(test::material(vec3(1.0f)));
    scene.spheres.push_back({vec3(0.0f), 1.0f, 0});
    scene.lights.push_back(test::directionalLight({0, -1, 0}));
    EXPECT_EQ(pack(scene).features,
              gpu::kSceneSpheres | gpu::kSceneDirectionalLights | gpu::kScenePhongMaterials);

    Material textured = test::material(vec3(1.0f));
    scene.images.push_back(test::fourColours());
    scene.textures.push_back(Texture{0, Wrap::Repeat, Wrap::Repeat, Filter::Linear});
    textured.diffuseTexture.texture = 0;
    textured.occlusionTexture.texture = 0;
    textured.metallicRoughness = MetallicRoughness{};
    scene.materials.push_back(textured);
    Triangle triangle{{vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)}, {}, 1};
    triangle.texcoords[0] = std::array<vec2, 3>{vec2(0.0f), vec2(1.0f), vec2(0.5f)};
    scene.triangles.push_back(triangle);
    scene.planes.push_back({vec3(0.0f), vec3(0, 1, 0), 0});
    Light spot = test::pointLight(vec3(0.0f));
    spot.type = LightType::Spot;
    scene.lights.push_back(spot);
    EXPECT_EQ(pack(scene).features,
              gpu::kSceneSpheres | gpu::kScenePlanes | gpu::kSceneTriangles |
                  gpu::kSceneTriangleAttributes | gpu::kSceneMetallicRoughness |
                  gpu::kSceneBaseColorTextures | gpu::kSceneOcclusionTextures |
                  gpu::kScenePositionalLights | gpu::kSceneSpotLights |
                  gpu::kSceneDirectionalLights | gpu::kScenePhongMaterials |
                  gpu::kSceneBlinnMaterials | gpu::kSceneBilinearFiltering);

    textured.normalTexture.texture = 0;
    textured.emissiveTexture.texture = 0;
    textured.metallicRoughnessTexture.texture = 0;
    textured.transmissionTexture.texture = 0;
    scene.materials[1] = textured;
    scene.lights = {test::pointLight(vec3(0.0f))};
    const int toneMaps = gpu::kSceneToneMapNone | gpu::kSceneToneMapReinhard |
                         gpu::kSceneToneMapAces | gpu::kSceneToneMapPbrNeutral;
    EXPECT_EQ(pack(scene).features,
              gpu::kSceneFeaturesAll & ~(gpu::kSceneSpotLights | gpu::kSceneDirectionalLights |
                                         gpu::kSceneNearestFiltering | toneMaps |
                                         gpu::kSceneMaskedPlanes |
                                         gpu::kSceneTranslucentPlanes |
                                         gpu::kSceneTranslucentTextures |
                                         gpu::kSceneVertexColours));

    // Its one texture is filtered bilinearly; a nearest one adds its bit.
    EXPECT_EQ(pack(scene).features & (gpu::kSceneBilinearFiltering | gpu::kSceneNearestFiltering),
              gpu::kSceneBilinearFiltering);
    scene.textures.push_back(Texture{0, Wrap::Clamp, Wrap::Clamp, Filter::Nearest});
    scene.materials[1].emissiveTexture.texture = 1;
    EXPECT_EQ(pack(scene).features & (gpu::kSceneBilinearFiltering | gpu::kSceneNearestFiltering),
              gpu::kSceneBilinearFiltering | gpu::kSceneNearestFiltering);
    scene.materials[1] = test::material(vec3(1.0f));
    scene.materials[1].diffuseTexture.texture = 1;
    EXPECT_EQ(pack(scene).features & (gpu::kSceneBilinearFiltering | gpu::kSceneNearestFiltering),
              gpu::kSceneNearestFiltering);

    // The tone map is one of them, or none for the default clamp.
    const std::pair<ToneMap, int> toneMapFeatures[] = {
        {ToneMap::Clamp, 0},
        {ToneMap::None, gpu::kSceneToneMapNone},
        {ToneMap::Reinhard, gpu::kSceneToneMapReinhard},
        {ToneMap::Aces, gpu::kSceneToneMapAces},
        {ToneMap::PbrNeutral, gpu::kSceneToneMapPbrNeutral}};
    for (const auto& [toneMap, feature] : toneMapFeatures) {
        scene.toneMap = toneMap;
        EXPECT_EQ(pack(scene).features & toneMaps, feature);
    }

    // A plane's tests are features of their own, whatever the other primitives need.
    const int planeTests = gpu::kSceneMaskedPlanes | gpu::kSceneTranslucentPlanes;
    Material floor = test::material(vec3(1.0f));
    scene.materials[1].alphaMode = AlphaMode::Blend;
    scene.materials.push_back(floor);
    scene.planes[0].material = 2;
    EXPECT_EQ(pack(scene).features & planeTests, 0);
    scene.materials[2].alphaMode = AlphaMode::Mask;
    EXPECT_EQ(pack(scene).features & planeTests, gpu::kSceneMaskedPlanes);
    scene.materials[2].alphaMode = AlphaMode::Blend;
    EXPECT_EQ(pack(scene).features & planeTests, gpu::kSceneTranslucentPlanes);
    scene.materials[2].alphaMode = AlphaMode::Opaque;
    scene.materials[2].transmissive = vec3(0.5f);
    EXPECT_EQ(pack(scene).features & planeTests, gpu::kSceneTranslucentPlanes);

    // So are the textures that a shadow ray samples at a translucent surface (lightThrough):
    // the base colour of the triangle's blended material 1, not an opaque one's, nor those a
    // glass lacks.
    const auto translucentTextures = [&] {
        return pack(scene).features & gpu::kSceneTranslucentTextures;
    };
    EXPECT_EQ(translucentTextures(), gpu::kSceneTranslucentTextures);
    scene.materials[1].alphaMode = AlphaMode::Opaque;
    EXPECT_EQ(translucentTextures(), 0);  // the plane's material 2 transmits, untextured
    scene.materials[2].diffuseTexture.texture = 0;
    EXPECT_EQ(translucentTextures(), 0);  // a Phong k_t is the material's own: no texture read
    scene.materials[2].alphaMode = AlphaMode::Blend;
    EXPECT_EQ(translucentTextures(), gpu::kSceneTranslucentTextures);
    scene.planes[0].material = 0;  // a material that no primitive uses counts for nothing
    EXPECT_EQ(translucentTextures(), 0);
    scene.planes[0].material = 2;
    // A glTF glass: its metallic-roughness or transmission texture alone.
    Material glass = test::material(vec3(1.0f));
    glass.metallicRoughness = MetallicRoughness{0.0f, 0.0f, 1.0f};
    glass.metallicRoughnessTexture.texture = 0;
    scene.materials[2] = glass;
    EXPECT_EQ(translucentTextures(), gpu::kSceneTranslucentTextures);
    scene.materials[2].metallicRoughnessTexture.texture = -1;
    EXPECT_EQ(translucentTextures(), 0);
    scene.materials[2].transmissionTexture.texture = 0;
    EXPECT_EQ(translucentTextures(), gpu::kSceneTranslucentTextures);
    scene.materials[2].metallicRoughness->transmission = 0.0f;  // opaque now
    EXPECT_EQ(translucentTextures(), 0);

    // Vertex colours: the triangle's uvs alone leave every colour white; a colour or an alpha
    // other than white is the feature.
    const auto vertexColours = [&] { return pack(scene).features & gpu::kSceneVertexColours; };
    EXPECT_EQ(vertexColours(), 0);
    scene.triangles[0].colors = std::array{vec3(1.0f), vec3(1.0f), vec3(1.0f)};
    EXPECT_EQ(vertexColours(), 0);  // white given is white
    scene.triangles[0].colors = std::array{vec3(1.0f), vec3(0.5f), vec3(1.0f)};
    EXPECT_EQ(vertexColours(), gpu::kSceneVertexColours);
    scene.triangles[0].colors.reset();
    scene.triangles[0].alphas = std::array{1.0f, 1.0f, 0.5f};
    EXPECT_EQ(vertexColours(), gpu::kSceneVertexColours);
}

TEST(Pack, VertexAlphaGoesWithTheColour) {
    Scene scene;
    scene.materials.push_back(test::material(vec3(1.0f)));
    Triangle t{{vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)}, {}, 0};
    t.alphas = std::array{0.25f, 0.5f, 1.0f};
    scene.triangles.push_back(t);
    const PackedScene packed = pack(scene);
    ASSERT_EQ(packed.triangleAttributes.size(), 1u);
    EXPECT_EQ(packed.triangleAttributes[0].color0, glm::vec4(1, 1, 1, 0.25f));
    EXPECT_EQ(packed.triangleAttributes[0].color1, glm::vec4(1, 1, 1, 0.5f));
}

}  // namespace
}  // namespace umbra
