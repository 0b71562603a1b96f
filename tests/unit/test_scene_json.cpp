// scene-format.md: the JSON scene loader. Valid scenes first (every value, then the
// defaults), then one test per error rule: each error is an InputError of one line,
// "<file>: <JSON path>: <what is wrong>".
#include "scene/scene_json.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>

#include <gtest/gtest.h>

#include "base/errors.h"

namespace umbra {
namespace {

Scene parse(std::string_view text) {
    return parseSceneJson(text, "test.json", ".");
}

// Exact: each number of these tests is a float literal that the loader rounds the same way.
::testing::AssertionResult same(vec3 actual, vec3 expected) {
    if (actual == expected) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "(" << actual.x << ", " << actual.y << ", " << actual.z << ") != (" << expected.x
           << ", " << expected.y << ", " << expected.z << ")";
}

int materialIndex(const Scene& scene, std::string_view name) {
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        if (scene.materials[i].name == name) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no material " << name;
    return -1;
}

// ---- Small valid scenes to put one mistake into ------------------------------------------

constexpr std::string_view kMinimal = R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0]}})";

// The minimal scene with `fields` added at the top level.
std::string sceneWith(std::string_view fields) {
    return R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0]}, )" + std::string(fields) +
           "}";
}
std::string withCamera(std::string_view camera) {
    return R"({"camera": )" + std::string(camera) + "}";
}
std::string withMaterial(std::string_view material) {
    return sceneWith(R"("materials": {"red": )" + std::string(material) + "}");
}
std::string withLight(std::string_view light) {
    return sceneWith(R"("lights": [)" + std::string(light) + "]");
}
std::string withObject(std::string_view object) {
    return sceneWith(R"("materials": {"red": {}}, "objects": [)" + std::string(object) + "]");
}

// Parsing `text` throws an InputError whose message is one line that starts with
// "test.json: <path>: " and contains `fragment`.
void expectError(const std::string& text, std::string_view path, std::string_view fragment) {
    SCOPED_TRACE(text);
    try {
        parse(text);
        ADD_FAILURE() << "parsed without an error; expected one at " << path;
    } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_TRUE(message.starts_with("test.json: " + std::string(path) + ": ")) << message;
        EXPECT_NE(message.find(fragment), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

// Parsing `text` throws an InputError whose message is exactly `message`.
void expectExactError(const std::string& text, std::string_view message) {
    SCOPED_TRACE(text);
    try {
        parse(text);
        ADD_FAILURE() << "parsed without an error; expected: " << message;
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()), message);
    }
}

// ---- Valid scenes ----------------------------------------------------------------------------

// scene-format.md's example, less the mesh object (glTF is not supported yet).
constexpr std::string_view kSpecExample = R"({
  "camera": {
    "position": [0, 1, 6], "target": [0, 0.5, 0], "up": [0, 1, 0],
    "fov": 45, "width": 800, "height": 600
  },
  "background": [0.02, 0.02, 0.05],
  "ambient": [0.1, 0.1, 0.1],
  "samples": 1,
  "shadowBias": 1e-4,
  "output": { "encoding": "linear" },
  "materials": {
    "red":   { "diffuse": [1, 0, 0], "specular": [1, 1, 1], "shininess": 50 },
    "floor": { "ambient": [0.5, 0.5, 0.5], "diffuse": [0.8, 0.8, 0.8],
               "specular": [0, 0, 0], "shininess": 1 }
  },
  "lights": [
    { "type": "point", "position": [-4, 6, 5], "diffuse": [1, 1, 1],
      "specular": [1, 1, 1], "attenuation": [1, 0, 0.01] },
    { "type": "spot", "position": [3, 5, 2], "direction": [-0.5, -1, -0.3],
      "innerAngle": 12, "outerAngle": 20, "diffuse": [0.8, 0.7, 0.5],
      "specular": [1, 1, 1] },
    { "type": "directional", "direction": [0.3, -1, -0.2],
      "diffuse": [0.2, 0.2, 0.25], "specular": [0, 0, 0] }
  ],
  "objects": [
    { "type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "red" },
    { "type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor" },
    { "type": "triangle", "vertices": [[-3, 0, -2], [-1, 0, -2], [-2, 2, -2]],
      "normals": [[0, 0, 1], [0, 0, 1], [0, 0, 1]], "material": "red" }
  ]
})";

TEST(SceneJson, ReadsEveryValueOfTheSpecExample) {
    const Scene scene = parse(kSpecExample);

    const Camera& camera = scene.camera;
    EXPECT_TRUE(same(camera.position, {0.0f, 1.0f, 6.0f}));
    EXPECT_TRUE(same(camera.target, {0.0f, 0.5f, 0.0f}));
    EXPECT_TRUE(same(camera.up, {0.0f, 1.0f, 0.0f}));
    EXPECT_EQ(camera.fov, 45.0f);
    EXPECT_EQ(camera.projection, Projection::Perspective);
    EXPECT_EQ(camera.width, 800);
    EXPECT_EQ(camera.height, 600);

    EXPECT_TRUE(same(scene.background, {0.02f, 0.02f, 0.05f}));
    EXPECT_TRUE(same(scene.ambient, {0.1f, 0.1f, 0.1f}));
    EXPECT_EQ(scene.samples, 1);
    EXPECT_EQ(scene.shadowBias, 1e-4f);
    EXPECT_EQ(scene.encoding, Encoding::Linear);

    ASSERT_EQ(scene.materials.size(), 2u);
    const int red = materialIndex(scene, "red");
    const int floor = materialIndex(scene, "floor");
    ASSERT_GE(red, 0);
    ASSERT_GE(floor, 0);
    const Material& r = scene.materials[red];
    EXPECT_TRUE(same(r.diffuse, {1.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(r.ambient, {1.0f, 0.0f, 0.0f}));  // its diffuse
    EXPECT_TRUE(same(r.specular, {1.0f, 1.0f, 1.0f}));
    EXPECT_TRUE(same(r.emissive, {0.0f, 0.0f, 0.0f}));
    EXPECT_EQ(r.shininess, 50.0f);
    EXPECT_EQ(r.model, ShadingModel::Phong);
    const Material& f = scene.materials[floor];
    EXPECT_TRUE(same(f.ambient, {0.5f, 0.5f, 0.5f}));
    EXPECT_TRUE(same(f.diffuse, {0.8f, 0.8f, 0.8f}));
    EXPECT_TRUE(same(f.specular, {0.0f, 0.0f, 0.0f}));
    EXPECT_EQ(f.shininess, 1.0f);

    ASSERT_EQ(scene.lights.size(), 3u);
    const Light& point = scene.lights[0];
    EXPECT_EQ(point.type, LightType::Point);
    EXPECT_TRUE(same(point.position, {-4.0f, 6.0f, 5.0f}));
    EXPECT_TRUE(same(point.diffuse, {1.0f, 1.0f, 1.0f}));
    EXPECT_TRUE(same(point.specular, {1.0f, 1.0f, 1.0f}));
    EXPECT_TRUE(same(point.attenuation, {1.0f, 0.0f, 0.01f}));
    EXPECT_FALSE(point.range.has_value());
    const Light& spot = scene.lights[1];
    EXPECT_EQ(spot.type, LightType::Spot);
    EXPECT_TRUE(same(spot.position, {3.0f, 5.0f, 2.0f}));
    EXPECT_TRUE(same(spot.direction, {-0.5f, -1.0f, -0.3f}));  // as given, not normalized
    EXPECT_EQ(spot.innerAngle, 12.0f);
    EXPECT_EQ(spot.outerAngle, 20.0f);
    EXPECT_TRUE(same(spot.diffuse, {0.8f, 0.7f, 0.5f}));
    EXPECT_TRUE(same(spot.specular, {1.0f, 1.0f, 1.0f}));
    EXPECT_TRUE(same(spot.attenuation, {1.0f, 0.0f, 0.0f}));
    const Light& directional = scene.lights[2];
    EXPECT_EQ(directional.type, LightType::Directional);
    EXPECT_TRUE(same(directional.direction, {0.3f, -1.0f, -0.2f}));
    EXPECT_TRUE(same(directional.diffuse, {0.2f, 0.2f, 0.25f}));
    EXPECT_TRUE(same(directional.specular, {0.0f, 0.0f, 0.0f}));

    ASSERT_EQ(scene.spheres.size(), 1u);
    EXPECT_TRUE(same(scene.spheres[0].center, {0.0f, 1.0f, 0.0f}));
    EXPECT_EQ(scene.spheres[0].radius, 1.0f);
    EXPECT_EQ(scene.spheres[0].material, red);

    ASSERT_EQ(scene.planes.size(), 1u);
    EXPECT_TRUE(same(scene.planes[0].point, {0.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(scene.planes[0].normal, {0.0f, 1.0f, 0.0f}));
    EXPECT_EQ(scene.planes[0].material, floor);

    ASSERT_EQ(scene.triangles.size(), 1u);
    const Triangle& triangle = scene.triangles[0];
    EXPECT_TRUE(same(triangle.vertices[0], {-3.0f, 0.0f, -2.0f}));
    EXPECT_TRUE(same(triangle.vertices[1], {-1.0f, 0.0f, -2.0f}));
    EXPECT_TRUE(same(triangle.vertices[2], {-2.0f, 2.0f, -2.0f}));
    ASSERT_TRUE(triangle.normals.has_value());
    for (const vec3& n : *triangle.normals) EXPECT_TRUE(same(n, {0.0f, 0.0f, 1.0f}));
    EXPECT_EQ(triangle.material, red);
}

TEST(SceneJson, MinimalSceneGetsTheSpecDefaults) {
    const Scene scene = parse(kMinimal);
    EXPECT_TRUE(same(scene.camera.position, {0.0f, 0.0f, 5.0f}));
    EXPECT_TRUE(same(scene.camera.target, {0.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(scene.camera.up, {0.0f, 1.0f, 0.0f}));
    EXPECT_EQ(scene.camera.fov, 45.0f);
    EXPECT_EQ(scene.camera.projection, Projection::Perspective);
    EXPECT_EQ(scene.camera.width, 640);
    EXPECT_EQ(scene.camera.height, 480);
    EXPECT_TRUE(same(scene.background, {0.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(scene.ambient, {0.0f, 0.0f, 0.0f}));
    EXPECT_EQ(scene.samples, 1);
    EXPECT_EQ(scene.shadowBias, 1e-4f);
    EXPECT_EQ(scene.encoding, Encoding::Linear);
    EXPECT_EQ(scene.exposure, 0.0f);
    EXPECT_EQ(scene.toneMap, ToneMap::Clamp);
    EXPECT_EQ(scene.maxDepth, 4);
    EXPECT_TRUE(scene.materials.empty());
    EXPECT_TRUE(scene.lights.empty());
    EXPECT_TRUE(scene.spheres.empty());
    EXPECT_TRUE(scene.planes.empty());
    EXPECT_TRUE(scene.triangles.empty());
}

TEST(SceneJson, EmptyMaterialGetsDefaultsAndAmbientFollowsDiffuse) {
    const Scene scene =
        parse(sceneWith(R"("materials": {"plain": {}, "green": {"diffuse": [0, 1, 0]}})"));
    const Material& plain = scene.materials[materialIndex(scene, "plain")];
    EXPECT_TRUE(same(plain.diffuse, {0.8f, 0.8f, 0.8f}));
    EXPECT_TRUE(same(plain.ambient, {0.8f, 0.8f, 0.8f}));
    EXPECT_TRUE(same(plain.specular, {0.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(plain.emissive, {0.0f, 0.0f, 0.0f}));
    EXPECT_EQ(plain.shininess, 1.0f);
    EXPECT_EQ(plain.model, ShadingModel::Phong);
    // v2 (shading.md §2a, §3, §7): no reflection or transmission, opaque, double-sided, lit.
    EXPECT_FALSE(plain.reflective.has_value());
    EXPECT_TRUE(same(plain.transmissive, {0.0f, 0.0f, 0.0f}));
    EXPECT_EQ(plain.ior, 1.5f);
    EXPECT_FALSE(plain.thin);
    EXPECT_FALSE(plain.fresnel);
    EXPECT_EQ(plain.f90, 1.0f);
    EXPECT_EQ(plain.alphaMode, AlphaMode::Opaque);
    EXPECT_EQ(plain.alpha, 1.0f);
    EXPECT_EQ(plain.alphaCutoff, 0.5f);
    EXPECT_TRUE(plain.doubleSided);
    EXPECT_FALSE(plain.unlit);
    const Material& green = scene.materials[materialIndex(scene, "green")];
    EXPECT_TRUE(same(green.ambient, {0.0f, 1.0f, 0.0f}));
}

TEST(SceneJson, LightsGetWhiteColoursAndNoAttenuationByDefault) {
    const Scene scene = parse(withLight(R"({"type": "point", "position": [1, 2, 3]})"));
    ASSERT_EQ(scene.lights.size(), 1u);
    const Light& light = scene.lights[0];
    EXPECT_TRUE(same(light.diffuse, {1.0f, 1.0f, 1.0f}));
    EXPECT_TRUE(same(light.specular, {1.0f, 1.0f, 1.0f}));
    EXPECT_TRUE(same(light.attenuation, {1.0f, 0.0f, 0.0f}));
    EXPECT_FALSE(light.range.has_value());
}

TEST(SceneJson, ReadsTheOptionalFieldsTheExampleLacks) {
    const Scene scene = parse(R"({
      "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "projection": "orthographic",
                 "orthoHeight": 4, "fov": 30, "width": 16384, "height": 1},
      "samples": 16, "shadowBias": 0,
      "output": {"encoding": "srgb"},
      "materials": {"glow": {"emissive": [2, 1, 0.5], "model": "blinn", "shininess": 0}},
      "lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0],
                  "innerAngle": 0, "outerAngle": 90, "range": 7.5, "attenuation": [0, 0, 1]}]
    })");
    EXPECT_EQ(scene.camera.projection, Projection::Orthographic);
    EXPECT_EQ(scene.camera.orthoHeight, 4.0f);
    EXPECT_EQ(scene.camera.fov, 30.0f);
    EXPECT_EQ(scene.camera.width, 16384);
    EXPECT_EQ(scene.camera.height, 1);
    EXPECT_EQ(scene.samples, 16);
    EXPECT_EQ(scene.shadowBias, 0.0f);
    EXPECT_EQ(scene.encoding, Encoding::Srgb);
    ASSERT_EQ(scene.materials.size(), 1u);
    EXPECT_TRUE(same(scene.materials[0].emissive, {2.0f, 1.0f, 0.5f}));
    EXPECT_EQ(scene.materials[0].model, ShadingModel::Blinn);
    EXPECT_EQ(scene.materials[0].shininess, 0.0f);
    ASSERT_EQ(scene.lights.size(), 1u);
    EXPECT_EQ(scene.lights[0].innerAngle, 0.0f);
    EXPECT_EQ(scene.lights[0].outerAngle, 90.0f);
    ASSERT_TRUE(scene.lights[0].range.has_value());
    EXPECT_EQ(*scene.lights[0].range, 7.5f);
    EXPECT_TRUE(same(scene.lights[0].attenuation, {0.0f, 0.0f, 1.0f}));
}

TEST(SceneJson, ObjectsReferToMaterialsByIndexInNameOrder) {
    const Scene scene = parse(sceneWith(R"(
      "materials": {"zinc": {}, "amber": {}, "moss": {}},
      "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "moss"},
                  {"type": "sphere", "center": [0, 0, 0], "radius": 2, "material": "zinc"}])"));
    ASSERT_EQ(scene.materials.size(), 3u);
    EXPECT_EQ(scene.materials[0].name, "amber");
    EXPECT_EQ(scene.materials[1].name, "moss");
    EXPECT_EQ(scene.materials[2].name, "zinc");
    ASSERT_EQ(scene.spheres.size(), 2u);
    EXPECT_EQ(scene.spheres[0].material, 1);
    EXPECT_EQ(scene.spheres[1].material, 2);
}

TEST(SceneJson, TriangleWithoutNormalsHasNone) {
    const Scene scene = parse(withObject(R"({"type": "triangle", "material": "red",
                                              "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]})"));
    ASSERT_EQ(scene.triangles.size(), 1u);
    EXPECT_FALSE(scene.triangles[0].normals.has_value());
}

TEST(SceneJson, IntegralNumbersWrittenWithAFractionAreIntegers) {
    const Scene scene = parse(withCamera(
        R"({"position": [0, 0, 5], "target": [0, 0, 0], "width": 800.0, "height": 6e2})"));
    EXPECT_EQ(scene.camera.width, 800);
    EXPECT_EQ(scene.camera.height, 600);
}

TEST(SceneJson, ExtrasAreAllowedInEveryObjectAndIgnored) {
    const Scene scene = parse(R"({
      "extras": {"author": "me", "anything": [1, "two", null]},
      "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "extras": 1},
      "output": {"extras": true},
      "materials": {"extras": {"not": "a material"}, "red": {"extras": "x"}},
      "lights": [{"type": "point", "position": [0, 0, 0], "extras": {}}],
      "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "red",
                   "extras": [{"bogus": -1}]}]
    })");
    ASSERT_EQ(scene.materials.size(), 1u);
    EXPECT_EQ(scene.materials[0].name, "red");
    EXPECT_EQ(scene.lights.size(), 1u);
    EXPECT_EQ(scene.spheres.size(), 1u);
}

// ---- Valid scenes: the v2 keys (shading.md §2a, §3, §5, §7) ----------------------------------

TEST(SceneJson, ReadsEveryV2Key) {
    const Scene scene = parse(sceneWith(R"(
      "maxDepth": 8,
      "output": {"encoding": "srgb", "exposure": -1.5, "toneMap": "aces"},
      "materials": {
        "glass": {"reflective": [0.25, 0.5, 0.125], "transmissive": [0.75, 0.5, 0.875],
                  "ior": 1.33, "thin": true, "fresnel": true, "alphaMode": "mask",
                  "alpha": 0.25, "alphaCutoff": 0.75, "doubleSided": false, "unlit": true}})"));
    EXPECT_EQ(scene.maxDepth, 8);
    EXPECT_EQ(scene.encoding, Encoding::Srgb);
    EXPECT_EQ(scene.exposure, -1.5f);
    EXPECT_EQ(scene.toneMap, ToneMap::Aces);
    ASSERT_EQ(scene.materials.size(), 1u);
    const Material& glass = scene.materials[0];
    ASSERT_TRUE(glass.reflective.has_value());
    EXPECT_TRUE(same(*glass.reflective, {0.25f, 0.5f, 0.125f}));
    EXPECT_TRUE(same(glass.transmissive, {0.75f, 0.5f, 0.875f}));
    EXPECT_EQ(glass.ior, 1.33f);
    EXPECT_TRUE(glass.thin);
    EXPECT_TRUE(glass.fresnel);
    EXPECT_EQ(glass.f90, 1.0f);  // not a key of JSON scenes: glTF's only (shading.md §8)
    EXPECT_EQ(glass.alphaMode, AlphaMode::Mask);
    EXPECT_EQ(glass.alpha, 0.25f);
    EXPECT_EQ(glass.alphaCutoff, 0.75f);
    EXPECT_FALSE(glass.doubleSided);
    EXPECT_TRUE(glass.unlit);
}

TEST(SceneJson, FalseFlagsAndTheEndsOfEachRangeAreRead) {
    const Scene scene = parse(sceneWith(R"(
      "maxDepth": 0, "output": {"exposure": 20},
      "materials": {"a": {"thin": false, "fresnel": false, "doubleSided": true, "unlit": false,
                          "alpha": 0, "alphaCutoff": 1, "reflective": [1, 0, 0],
                          "transmissive": [0, 1, 1], "ior": 1e-3}})"));
    EXPECT_EQ(scene.maxDepth, 0);
    EXPECT_EQ(scene.exposure, 20.0f);
    const Material& a = scene.materials[0];
    EXPECT_FALSE(a.thin);
    EXPECT_FALSE(a.fresnel);
    EXPECT_TRUE(a.doubleSided);
    EXPECT_FALSE(a.unlit);
    EXPECT_EQ(a.alpha, 0.0f);
    EXPECT_EQ(a.alphaCutoff, 1.0f);
    EXPECT_TRUE(same(*a.reflective, {1.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(a.transmissive, {0.0f, 1.0f, 1.0f}));
    EXPECT_EQ(a.ior, 1e-3f);
    EXPECT_EQ(parse(sceneWith(R"("output": {"exposure": -20})")).exposure, -20.0f);
}

// shading.md §7: with fresnel, a written reflective is F0 even when it is black; an absent
// one leaves F0 to ior.
TEST(SceneJson, ReflectiveWrittenAsBlackIsStillGiven) {
    const Scene scene = parse(sceneWith(R"("materials": {
      "black": {"reflective": [0, 0, 0], "fresnel": true}, "absent": {"fresnel": true}})"));
    const Material& black = scene.materials[materialIndex(scene, "black")];
    ASSERT_TRUE(black.reflective.has_value());
    EXPECT_TRUE(same(*black.reflective, {0.0f, 0.0f, 0.0f}));
    EXPECT_FALSE(scene.materials[materialIndex(scene, "absent")].reflective.has_value());
}

TEST(SceneJson, EveryToneMapAndAlphaModeName) {
    const std::pair<const char*, ToneMap> toneMaps[] = {{"clamp", ToneMap::Clamp},
                                                        {"none", ToneMap::None},
                                                        {"reinhard", ToneMap::Reinhard},
                                                        {"aces", ToneMap::Aces},
                                                        {"pbrNeutral", ToneMap::PbrNeutral}};
    for (const auto& [name, toneMap] : toneMaps) {
        EXPECT_EQ(
            parse(sceneWith(R"("output": {"toneMap": ")" + std::string(name) + "\"}")).toneMap,
            toneMap)
            << name;
    }
    const std::pair<const char*, AlphaMode> alphaModes[] = {
        {"opaque", AlphaMode::Opaque}, {"mask", AlphaMode::Mask}, {"blend", AlphaMode::Blend}};
    for (const auto& [name, alphaMode] : alphaModes) {
        EXPECT_EQ(parse(withMaterial(R"({"alphaMode": ")" + std::string(name) + "\"}"))
                      .materials[0]
                      .alphaMode,
                  alphaMode)
            << name;
    }
}

// scene-format.md: "opaque: α = 1, whatever the values": alpha and alphaCutoff are read in
// every mode, as glTF writes them.
TEST(SceneJson, AlphaAndAlphaCutoffAreReadWhateverTheMode) {
    const Material m = parse(withMaterial(R"({"alpha": 0.5, "alphaCutoff": 0.25})")).materials[0];
    EXPECT_EQ(m.alphaMode, AlphaMode::Opaque);
    EXPECT_EQ(m.alpha, 0.5f);
    EXPECT_EQ(m.alphaCutoff, 0.25f);
}

// Compared in float as the backends add them: decimals that sum to 1 are 1.
TEST(SceneJson, ReflectivePlusTransmissiveMayBeExactlyOne) {
    const Material m = parse(withMaterial(R"({"reflective": [0.6, 0.7, 0.1],
                                                "transmissive": [0.4, 0.3, 0.9]})"))
                           .materials[0];
    EXPECT_TRUE(same(*m.reflective, {0.6f, 0.7f, 0.1f}));
    EXPECT_TRUE(same(m.transmissive, {0.4f, 0.3f, 0.9f}));
}

// ---- Not JSON --------------------------------------------------------------------------------

TEST(SceneJson, TextThatIsNotJsonIsReportedWithLineAndColumn) {
    expectError("{\n  \"camera\": }", "not valid JSON", "line 2, column");
    expectError("{'camera': 1}", "not valid JSON", "line 1");
}

// README "Limits": each light costs a shadow ray per hit. Refused while the text is read.
TEST(SceneJson, MoreThan65536LightsAreRefused) {
    std::string lights;
    for (int i = 0; i < 10'000'000; ++i) lights += i == 0 ? "{}" : ",{}";
    expectError(withLight(lights), "lights", "more than 65536 lights, umbra's limit");
    const std::string light = R"({"type": "directional", "direction": [0, -1, 0]})";
    std::string most = light;
    for (std::size_t i = 1; i < kMaxLights; ++i) most += "," + light;
    EXPECT_EQ(parse(withLight(most)).lights.size(), kMaxLights);
    expectError(withLight(most + ",{}"), "lights", "more than 65536 lights, umbra's limit");
}

TEST(SceneJson, EmptyTextIsNotJson) {
    expectError("", "not valid JSON", "the text is empty");
    expectError("  \n\t ", "not valid JSON", "the text is empty");
}

TEST(SceneJson, TrailingGarbageIsNotJson) {
    expectError(std::string(kMinimal) + " x", "not valid JSON", "expected end of input");
    expectError(std::string(kMinimal) + std::string(kMinimal), "not valid JSON", "end of input");
}

TEST(SceneJson, CommentsAreNotJson) {
    expectError("// a scene\n" + std::string(kMinimal), "not valid JSON", "line 1");
}

TEST(SceneJson, NumberBeyondDoubleRangeIsNotJson) {
    expectError(withCamera(R"({"position": [0, 0, 1e400], "target": [0, 0, 0]})"), "not valid JSON",
                "number overflow parsing '1e400' at line 1");
}

TEST(SceneJson, InvalidUtf8IsNotJsonAndStaysOutOfTheMessage) {
    const std::string text = sceneWith("\"bad\xff\xfekey\": 1");
    expectError(text, "not valid JSON", "UTF-8");
    try {
        parse(text);
    } catch (const InputError& error) {
        for (const char c : std::string(error.what())) {
            EXPECT_LT(static_cast<unsigned char>(c), 0x80) << error.what();
        }
    }
}

TEST(SceneJson, DuplicateKeyIsAnError) {
    expectError(withCamera(R"({"position": [0, 0, 5], "target": [0, 0, 0], "fov": 40, "fov": 50})"),
                "camera.fov", "duplicate key");
    expectError(withObject(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "radius": 2,
                               "material": "red"})"),
                "objects[0].radius", "duplicate key");
}

// ---- Structure: required fields, types, unknown keys -------------------------------------------

TEST(SceneJson, RootMustBeAnObject) {
    expectError("[]", "(root)", "must be an object");
    expectError("42", "(root)", "must be an object");
    expectError("null", "(root)", "must be an object");
}

TEST(SceneJson, CameraIsRequired) {
    expectError("{}", "camera", "missing required field");
}

TEST(SceneJson, CameraPositionAndTargetAreRequired) {
    expectError(withCamera(R"({"target": [0, 0, 0]})"), "camera.position",
                "missing required field");
    expectError(withCamera(R"({"position": [0, 0, 5]})"), "camera.target",
                "missing required field");
}

TEST(SceneJson, WrongTypeSaysWhatWasExpected) {
    expectError(withCamera("[]"), "camera", "must be an object");
    expectError(withCamera(R"({"position": [0, 0, 5], "target": [0, 0, 0], "fov": "wide"})"),
                "camera.fov", "must be a number");
    expectError(withCamera(R"({"position": [0, 0, true], "target": [0, 0, 0]})"),
                "camera.position[2]", "must be a number");
    expectError(withCamera(R"({"position": [0, 5], "target": [0, 0, 0]})"), "camera.position",
                "must be an array of 3 numbers");
    expectError(withCamera(R"({"position": {"x": 0}, "target": [0, 0, 0]})"), "camera.position",
                "must be an array of 3 numbers");
    expectError(sceneWith(R"("samples": "4")"), "samples", "must be an integer");
    expectError(sceneWith(R"("output": "srgb")"), "output", "must be an object");
    expectError(sceneWith(R"("output": {"encoding": 1})"), "output.encoding", "must be a string");
    expectError(sceneWith(R"("materials": [])"), "materials", "must be an object");
    expectError(sceneWith(R"("lights": {})"), "lights", "must be an array");
    expectError(sceneWith(R"("objects": [7])"), "objects[0]", "must be an object");
    expectError(
        withObject(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": 0})"),
        "objects[0].material", "must be a string");
}

TEST(SceneJson, UnknownKeyAtTheRootIsAnError) {
    expectError(sceneWith(R"("cameras": {})"), "cameras", "unknown key");
}

TEST(SceneJson, UnknownKeyInTheCameraIsAnError) {
    expectError(withCamera(R"({"position": [0, 0, 5], "target": [0, 0, 0], "fovy": 40})"),
                "camera.fovy", "unknown key");
}

TEST(SceneJson, UnknownKeyInOutputIsAnError) {
    expectError(sceneWith(R"("output": {"gamma": 2.2})"), "output.gamma", "unknown key");
}

TEST(SceneJson, UnknownKeyInAMaterialIsAnError) {
    expectError(withMaterial(R"({"shinyness": 5})"), "materials.red.shinyness", "unknown key");
}

TEST(SceneJson, UnknownKeyInALightIsAnError) {
    expectError(withLight(R"({"type": "point", "position": [0, 0, 0], "colour": [1, 1, 1]})"),
                "lights[0].colour", "unknown key");
}

TEST(SceneJson, UnknownKeyInAnObjectIsAnError) {
    expectError(withObject(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1,
                               "material": "red", "color": [1, 0, 0]})"),
                "objects[0].color", "unknown key");
}

// A misspelt required key is named as itself, not as the missing field it was meant to be.
TEST(SceneJson, UnknownKeyIsReportedBeforeAMissingField) {
    expectError(withObject(R"({"type": "sphere", "center": [0, 0, 0], "radious": 1,
                               "material": "red"})"),
                "objects[0].radious", "unknown key");
    expectError(withLight(R"({"typ": "point", "position": [0, 0, 0]})"), "lights[0].typ",
                "unknown key");
}

TEST(SceneJson, KeysThatAreNotPlainNamesAreQuotedInThePath) {
    expectError(sceneWith(R"("a.b": 1)"), R"(["a.b"])", "unknown key");
    expectError(sceneWith(R"("two\nlines": 1)"), R"(["two\nlines"])", "unknown key");
    expectError(sceneWith(R"("materials": {"my red": {"diffuse": [-1, 0, 0]}})"),
                R"(materials["my red"].diffuse[0])", "must be >= 0");
}

TEST(SceneJson, KeyOfAnotherTypeIsAnError) {
    expectError(withObject(R"({"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0],
                               "radius": 1, "material": "red"})"),
                "objects[0].radius", "not a field of a plane");
    expectError(withObject(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1,
                               "file": "a.obj", "material": "red"})"),
                "objects[0].file", "not a field of a sphere");
    expectError(withObject(R"({"type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                               "normal": [0, 0, 1], "material": "red"})"),
                "objects[0].normal", "not a field of a triangle");
    expectError(withLight(R"({"type": "point", "position": [0, 0, 0], "direction": [0, -1, 0]})"),
                "lights[0].direction", "not a field of a point light");
    expectError(withLight(R"({"type": "point", "position": [0, 0, 0], "innerAngle": 10})"),
                "lights[0].innerAngle", "not a field of a point light");
    expectError(withLight(R"({"type": "directional", "direction": [0, -1, 0],
                              "position": [0, 0, 0]})"),
                "lights[0].position", "not a field of a directional light");
    expectError(withCamera(R"({"position": [0, 0, 5], "target": [0, 0, 0], "orthoHeight": 2})"),
                "camera.orthoHeight", "not a field of a perspective camera");
}

// ---- Objects ---------------------------------------------------------------------------------

TEST(SceneJson, ObjectTypeMustBeKnown) {
    expectError(withObject(R"({"type": "cube", "material": "red"})"), "objects[0].type",
                R"(must be "sphere", "plane", "triangle" or "mesh", not "cube")");
    expectError(withObject(R"({"material": "red"})"), "objects[0].type", "missing required field");
}

TEST(SceneJson, UnknownMaterialIsNamed) {
    expectError(withObject(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1,
                               "material": "blue"})"),
                "objects[0].material", R"(unknown material "blue")");
}

TEST(SceneJson, ObjectNeedsAMaterial) {
    expectError(withObject(R"({"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0]})"),
                "objects[0].material", "missing required field");
}

TEST(SceneJson, ErrorInALaterObjectNamesItsIndex) {
    expectError(
        withObject(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "red"},
                   {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "red"},
                   {"type": "sphere", "center": [0, 0, 0], "material": "red"})"),
        "objects[2].radius", "missing required field");
}

TEST(SceneJson, SphereRadiusMustBePositive) {
    expectError(withObject(R"({"type": "sphere", "center": [0, 0, 0], "radius": 0,
                               "material": "red"})"),
                "objects[0].radius", "must be > 0");
    expectError(withObject(R"({"type": "sphere", "center": [0, 0, 0], "radius": -1,
                               "material": "red"})"),
                "objects[0].radius", "must be > 0");
}

TEST(SceneJson, PlaneNormalMustNotBeZero) {
    expectError(withObject(R"({"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 0],
                               "material": "red"})"),
                "objects[0].normal", "must not be zero");
}

TEST(SceneJson, TriangleNeedsExactlyThreeVertices) {
    expectError(withObject(R"({"type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0]],
                               "material": "red"})"),
                "objects[0].vertices", "must be an array of 3 points");
    expectError(withObject(R"({"type": "triangle",
                               "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]],
                               "material": "red"})"),
                "objects[0].vertices", "must be an array of 3 points");
    expectError(withObject(R"({"type": "triangle", "vertices": [[0, 0, 0], [1, 0], [0, 1, 0]],
                               "material": "red"})"),
                "objects[0].vertices[1]", "must be an array of 3 numbers");
}

TEST(SceneJson, TriangleNormalsMustBeThreeNonZeroVectors) {
    expectError(withObject(R"({"type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                               "normals": [[0, 0, 1], [0, 0, 1]], "material": "red"})"),
                "objects[0].normals", "must be an array of 3 vectors");
    expectError(withObject(R"({"type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                               "normals": [[0, 0, 1], [0, 0, 1], [0, 0, 0]], "material": "red"})"),
                "objects[0].normals[2]", "must not be zero");
}

// OBJ mesh objects: test_obj.cpp.
// glTF mesh objects: test_gltf.cpp.
TEST(SceneJson, GltfMeshObjectFileMustExist) {
    expectError(withObject(R"({"type": "mesh", "file": "models/Suzanne.gltf", "material": "red"})"),
                "objects[0].file", "cannot read: No such file or directory");
}

// ---- Camera ----------------------------------------------------------------------------------

TEST(SceneJson, FovMustBeBetween0And180Exclusive) {
    for (const char* fov : {"0", "180", "-10", "200"}) {
        expectError(withCamera(R"({"position": [0, 0, 5], "target": [0, 0, 0], "fov": )" +
                               std::string(fov) + "}"),
                    "camera.fov", "must be > 0 and < 180");
    }
    EXPECT_EQ(parse(withCamera(R"({"position": [0, 0, 5], "target": [0, 0, 0], "fov": 179.5})"))
                  .camera.fov,
              179.5f);
}

TEST(SceneJson, ImageSizeMustBeAnIntegerIn1To16384) {
    const auto camera = [](std::string_view size) {
        return withCamera(R"({"position": [0, 0, 5], "target": [0, 0, 0], )" + std::string(size) +
                          "}");
    };
    expectError(camera(R"("width": 0)"), "camera.width", "must be in 1..16384");
    expectError(camera(R"("width": 16385)"), "camera.width", "must be in 1..16384");
    expectError(camera(R"("width": 1e30)"), "camera.width", "must be in 1..16384");
    expectError(camera(R"("width": 18446744073709551615)"), "camera.width", "must be in 1..16384");
    expectError(camera(R"("height": -480)"), "camera.height", "must be in 1..16384");
    expectError(camera(R"("width": 640.5)"), "camera.width", "must be an integer");
    expectError(camera(R"("height": "480")"), "camera.height", "must be an integer");
}

TEST(SceneJson, OrthographicCameraNeedsAPositiveOrthoHeight) {
    expectError(withCamera(R"({"position": [0, 0, 5], "target": [0, 0, 0],
                               "projection": "orthographic"})"),
                "camera.orthoHeight", "missing required field");
    expectError(withCamera(R"({"position": [0, 0, 5], "target": [0, 0, 0],
                               "projection": "orthographic", "orthoHeight": 0})"),
                "camera.orthoHeight", "must be > 0");
}

TEST(SceneJson, ProjectionMustBePerspectiveOrOrthographic) {
    expectError(
        withCamera(R"({"position": [0, 0, 5], "target": [0, 0, 0], "projection": "fisheye"})"),
        "camera.projection", R"(must be "perspective" or "orthographic", not "fisheye")");
}

TEST(SceneJson, UpMustNotBeParallelToTheView) {
    expectError(withCamera(R"({"position": [0, 5, 0], "target": [0, 0, 0], "up": [0, 2, 0]})"),
                "camera.up", "must not be parallel to target - position");
    expectError(withCamera(R"({"position": [0, 0, 0], "target": [2, 2, 2], "up": [1, 1, 1]})"),
                "camera.up", "must not be parallel to target - position");
    // Looking straight down with the default up: the message says the up was not given.
    expectError(withCamera(R"({"position": [0, 5, 0], "target": [0, 0, 0]})"), "camera.up",
                "the default [0, 1, 0] is parallel");
    expectError(withCamera(R"({"position": [0, 0, 5], "target": [0, 0, 0], "up": [0, 0, 0]})"),
                "camera.up", "must not be zero");
}

TEST(SceneJson, TargetMustDifferFromPosition) {
    expectError(withCamera(R"({"position": [1, 2, 3], "target": [1, 2, 3]})"), "camera.target",
                "must differ from camera.position");
}

// ---- Scene-wide values -----------------------------------------------------------------------

TEST(SceneJson, SamplesMustBeAPerfectSquareUpTo1024) {
    expectError(sceneWith(R"("samples": 2)"), "samples", "must be a perfect square");
    expectError(sceneWith(R"("samples": 0)"), "samples", "must be in 1..1024");
    expectError(sceneWith(R"("samples": 1089)"), "samples", "must be in 1..1024");  // 33 * 33
    expectError(sceneWith(R"("samples": 1e30)"), "samples", "must be in 1..1024");
    expectError(sceneWith(R"("samples": 4.5)"), "samples", "must be an integer");
    EXPECT_EQ(parse(sceneWith(R"("samples": 1024)")).samples, 1024);
}

TEST(SceneJson, ShadowBiasMustNotBeNegative) {
    expectError(sceneWith(R"("shadowBias": -1e-4)"), "shadowBias", "must be >= 0");
}

TEST(SceneJson, EncodingMustBeLinearOrSrgb) {
    expectError(sceneWith(R"("output": {"encoding": "gamma"})"), "output.encoding",
                R"(must be "linear" or "srgb", not "gamma")");
}

TEST(SceneJson, NegativeColourIsAnError) {
    expectError(sceneWith(R"("background": [0, -0.1, 0])"), "background[1]", "must be >= 0");
    expectError(sceneWith(R"("ambient": [-1, 0, 0])"), "ambient[0]", "must be >= 0");
    expectError(withMaterial(R"({"diffuse": [0, 0, -0.5]})"), "materials.red.diffuse[2]",
                "must be >= 0");
    expectError(withMaterial(R"({"emissive": [0, -2, 0]})"), "materials.red.emissive[1]",
                "must be >= 0");
    expectError(withLight(R"({"type": "point", "position": [0, 0, 0], "specular": [1, 1, -1]})"),
                "lights[0].specular[2]", "must be >= 0");
}

TEST(SceneJson, NumberBeyondFloatRangeIsAnError) {
    expectError(withCamera(R"({"position": [0, 0, 5], "target": [0, 0, 0], "fov": 1e39})"),
                "camera.fov", "out of float range");
    expectError(withCamera(R"({"position": [0, 0, -1e39], "target": [0, 0, 0]})"),
                "camera.position[2]", "out of float range");
    expectError(withObject(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1e39,
                               "material": "red"})"),
                "objects[0].radius", "out of float range");
}

// ---- Materials -------------------------------------------------------------------------------

TEST(SceneJson, ShininessMustNotBeNegative) {
    expectError(withMaterial(R"({"shininess": -1})"), "materials.red.shininess", "must be >= 0");
}

TEST(SceneJson, MaterialModelMustBePhongOrBlinn) {
    expectError(withMaterial(R"({"model": "cook-torrance"})"), "materials.red.model",
                R"(must be "phong" or "blinn", not "cook-torrance")");
}

// ---- The v2 keys: types and ranges, each with its whole message ------------------------------

TEST(SceneJson, MaxDepthMustBeAnIntegerIn0To8) {
    expectExactError(sceneWith(R"("maxDepth": 9)"), "test.json: maxDepth: must be in 0..8");
    expectExactError(sceneWith(R"("maxDepth": -1)"), "test.json: maxDepth: must be in 0..8");
    expectExactError(sceneWith(R"("maxDepth": 2.5)"), "test.json: maxDepth: must be an integer");
    expectExactError(sceneWith(R"("maxDepth": "4")"), "test.json: maxDepth: must be an integer");
    expectExactError(sceneWith(R"("maxDepth": true)"), "test.json: maxDepth: must be an integer");
}

TEST(SceneJson, ExposureMustBeANumberInMinus20To20) {
    expectExactError(sceneWith(R"("output": {"exposure": 20.5})"),
                     "test.json: output.exposure: must be in [-20, 20]");
    expectExactError(sceneWith(R"("output": {"exposure": -21})"),
                     "test.json: output.exposure: must be in [-20, 20]");
    expectExactError(sceneWith(R"("output": {"exposure": "+1"})"),
                     "test.json: output.exposure: must be a number");
}

TEST(SceneJson, ToneMapMustBeOneOfTheFiveCurves) {
    expectExactError(sceneWith(R"("output": {"toneMap": "filmic"})"),
                     "test.json: output.toneMap: must be \"clamp\", \"none\", \"reinhard\", "
                     "\"aces\" or \"pbrNeutral\", not \"filmic\"");
    expectExactError(sceneWith(R"("output": {"toneMap": "ACES"})"),
                     "test.json: output.toneMap: must be \"clamp\", \"none\", \"reinhard\", "
                     "\"aces\" or \"pbrNeutral\", not \"ACES\"");
    expectExactError(sceneWith(R"("output": {"toneMap": 2})"),
                     "test.json: output.toneMap: must be a string");
}

TEST(SceneJson, ReflectiveAndTransmissiveAreColoursIn0To1) {
    for (const char* key : {"reflective", "transmissive"}) {
        const auto material = [&](std::string_view value) {
            return withMaterial("{\"" + std::string(key) + "\": " + std::string(value) + "}");
        };
        const std::string path = "test.json: materials.red." + std::string(key);
        expectExactError(material("[0, 1.5, 0]"), path + "[1]: must be in [0, 1]");
        expectExactError(material("[0, 0, -0.25]"), path + "[2]: must be in [0, 1]");
        expectExactError(material("[0, 0, 1e39]"),
                         path + "[2]: is out of float range (magnitude above 3.4e38)");
        expectExactError(material("[true, 0, 0]"), path + "[0]: must be a number");
        expectExactError(material("[0.5, 0.5]"), path + ": must be an array of 3 numbers");
        expectExactError(material("0.5"), path + ": must be an array of 3 numbers");
    }
}

TEST(SceneJson, ReflectivePlusTransmissiveMustNotExceed1InAnyChannel) {
    expectExactError(withMaterial(R"({"reflective": [0.5, 0.6, 0],
                                      "transmissive": [0.5, 0.5, 0]})"),
                     "test.json: materials.red: reflective + transmissive must be <= 1 in every "
                     "channel, but green is 0.6 + 0.5");
    // The first channel over 1 is named.
    expectExactError(withMaterial(R"({"reflective": [0.25, 0, 1],
                                      "transmissive": [0.875, 0, 0.125]})"),
                     "test.json: materials.red: reflective + transmissive must be <= 1 in every "
                     "channel, but red is 0.25 + 0.875");
    // An absent reflective counts as black; the sum is also checked without fresnel.
    EXPECT_NO_THROW(parse(withMaterial(R"({"transmissive": [1, 1, 1]})")));
}

TEST(SceneJson, IorMustBePositive) {
    expectExactError(withMaterial(R"({"ior": 0})"), "test.json: materials.red.ior: must be > 0");
    expectExactError(withMaterial(R"({"ior": -1.5})"), "test.json: materials.red.ior: must be > 0");
    expectExactError(withMaterial(R"({"ior": "glass"})"),
                     "test.json: materials.red.ior: must be a number");
}

TEST(SceneJson, MaterialFlagsMustBeJsonBooleans) {
    for (const char* key : {"thin", "fresnel", "doubleSided", "unlit"}) {
        for (const char* value : {"1", "0", "\"true\"", "null", "[true]"}) {
            expectExactError(
                withMaterial("{\"" + std::string(key) + "\": " + std::string(value) + "}"),
                "test.json: materials.red." + std::string(key) + ": must be true or false");
        }
    }
}

TEST(SceneJson, AlphaModeMustBeOpaqueMaskOrBlend) {
    expectExactError(withMaterial(R"({"alphaMode": "cutout"})"),
                     "test.json: materials.red.alphaMode: must be \"opaque\", \"mask\" or "
                     "\"blend\", not \"cutout\"");
    expectExactError(withMaterial(R"({"alphaMode": "BLEND"})"),
                     "test.json: materials.red.alphaMode: must be \"opaque\", \"mask\" or "
                     "\"blend\", not \"BLEND\"");
    expectExactError(withMaterial(R"({"alphaMode": false})"),
                     "test.json: materials.red.alphaMode: must be a string");
}

TEST(SceneJson, AlphaAndAlphaCutoffMustBeNumbersIn0To1) {
    for (const char* key : {"alpha", "alphaCutoff"}) {
        const std::string path = "test.json: materials.red." + std::string(key);
        for (const char* value : {"1.5", "-0.25", "2"}) {
            expectExactError(
                withMaterial("{\"" + std::string(key) + "\": " + std::string(value) + "}"),
                path + ": must be in [0, 1]");
        }
        expectExactError(withMaterial("{\"" + std::string(key) + "\": \"half\"}"),
                         path + ": must be a number");
    }
}

TEST(SceneJson, UnknownKeyNextToTheV2KeysIsStillAnError) {
    expectExactError(withMaterial(R"({"reflection": [1, 1, 1]})"),
                     "test.json: materials.red.reflection: unknown key");
    expectExactError(withMaterial(R"({"f90": 0.5})"), "test.json: materials.red.f90: unknown key");
    expectExactError(sceneWith(R"("output": {"tonemap": "aces"})"),
                     "test.json: output.tonemap: unknown key");
    expectExactError(sceneWith(R"("maxdepth": 2)"), "test.json: maxdepth: unknown key");
}

// ---- Lights ----------------------------------------------------------------------------------

TEST(SceneJson, LightTypeMustBeKnown) {
    expectError(withLight(R"({"type": "laser", "position": [0, 0, 0]})"), "lights[0].type",
                R"(must be "point", "spot" or "directional", not "laser")");
    expectError(withLight(R"({"position": [0, 0, 0]})"), "lights[0].type",
                "missing required field");
}

TEST(SceneJson, PointAndSpotLightsNeedAPosition) {
    expectError(withLight(R"({"type": "point"})"), "lights[0].position", "missing required field");
    expectError(withLight(R"({"type": "spot", "direction": [0, -1, 0], "innerAngle": 10,
                              "outerAngle": 20})"),
                "lights[0].position", "missing required field");
}

TEST(SceneJson, SpotAndDirectionalLightsNeedANonZeroDirection) {
    expectError(withLight(R"({"type": "directional"})"), "lights[0].direction",
                "missing required field");
    expectError(withLight(R"({"type": "spot", "position": [0, 0, 0], "innerAngle": 10,
                              "outerAngle": 20})"),
                "lights[0].direction", "missing required field");
    expectError(withLight(R"({"type": "directional", "direction": [0, 0, 0]})"),
                "lights[0].direction", "must not be zero");
}

TEST(SceneJson, SpotLightNeedsBothAngles) {
    expectError(withLight(R"({"type": "spot", "position": [0, 0, 0], "direction": [0, -1, 0],
                              "outerAngle": 20})"),
                "lights[0].innerAngle", "missing required field");
    expectError(withLight(R"({"type": "spot", "position": [0, 0, 0], "direction": [0, -1, 0],
                              "innerAngle": 10})"),
                "lights[0].outerAngle", "missing required field");
}

TEST(SceneJson, SpotInnerAngleMustNotExceedOuterAngle) {
    expectError(withLight(R"({"type": "spot", "position": [0, 0, 0], "direction": [0, -1, 0],
                              "innerAngle": 30, "outerAngle": 20})"),
                "lights[0].innerAngle", "must be <= outerAngle");
}

TEST(SceneJson, SpotAnglesMustBeWithin0To90) {
    expectError(withLight(R"({"type": "spot", "position": [0, 0, 0], "direction": [0, -1, 0],
                              "innerAngle": 10, "outerAngle": 95})"),
                "lights[0].outerAngle", "must be in 0..90");
    expectError(withLight(R"({"type": "spot", "position": [0, 0, 0], "direction": [0, -1, 0],
                              "innerAngle": -1, "outerAngle": 20})"),
                "lights[0].innerAngle", "must be in 0..90");
}

TEST(SceneJson, LightRangeMustBePositive) {
    expectError(withLight(R"({"type": "point", "position": [0, 0, 0], "range": 0})"),
                "lights[0].range", "must be > 0");
    expectError(withLight(R"({"type": "point", "position": [0, 0, 0], "range": -5})"),
                "lights[0].range", "must be > 0");
}

TEST(SceneJson, AttenuationMustNotBeAllZero) {
    expectError(withLight(R"({"type": "point", "position": [0, 0, 0], "attenuation": [0, 0, 0]})"),
                "lights[0].attenuation", "must not be all zero");
}

TEST(SceneJson, AttenuationMustNotBeNegative) {
    expectError(withLight(R"({"type": "point", "position": [0, 0, 0], "attenuation": [1, -1, 0]})"),
                "lights[0].attenuation[1]", "must be >= 0");
}

TEST(SceneJson, AttenuationAndRangeAreForPointAndSpotLightsOnly) {
    expectError(withLight(R"({"type": "directional", "direction": [0, -1, 0],
                              "attenuation": [1, 0, 0]})"),
                "lights[0].attenuation", "not a field of a directional light");
    expectError(withLight(R"({"type": "directional", "direction": [0, -1, 0], "range": 10})"),
                "lights[0].range", "not a field of a directional light");
}

// ---- Messages stay one line --------------------------------------------------------------------

TEST(SceneJson, ControlCharactersNeverReachTheMessage) {
    try {
        parseSceneJson("[]", "two\nlines.json", ".");
        ADD_FAILURE() << "parsed without an error";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()).find('\n'), std::string::npos) << error.what();
    }
}

// ---- Reading files ---------------------------------------------------------------------------

// A path of this test's own in the test temporary folder.
std::filesystem::path tempPath(std::string_view name) {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    return std::filesystem::path(::testing::TempDir()) /
           ("umbra_" + test + "_" + std::string(name));
}

void writeFile(const std::filesystem::path& file, std::string_view text) {
    std::ofstream out(file, std::ios::binary);
    out << text;
    ASSERT_TRUE(out.good()) << file;
}

// loadSceneJson(file) throws one line "<file>: " followed by `fragment`.
void expectLoadError(const std::filesystem::path& file, std::string_view fragment) {
    try {
        loadSceneJson(file);
        ADD_FAILURE() << "loaded without an error: " << file;
    } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_TRUE(message.starts_with(file.string() + ": " + std::string(fragment))) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

TEST(SceneJson, LoadsASceneFile) {
    const std::filesystem::path file = tempPath("scene.json");
    writeFile(file, kSpecExample);
    const Scene scene = loadSceneJson(file);
    EXPECT_EQ(scene.camera.width, 800);
    EXPECT_EQ(scene.spheres.size(), 1u);
    std::filesystem::remove(file);
}

TEST(SceneJson, LoadErrorsNameTheFile) {
    const std::filesystem::path file = tempPath("bad.json");
    writeFile(file, R"({"camera": {"position": [0, 0, 5]}})");
    expectLoadError(file, "camera.target: missing required field");
    std::filesystem::remove(file);
}

TEST(SceneJson, MissingFileCannotBeRead) {
    expectLoadError(tempPath("does_not_exist.json"), "cannot read: ");
}

TEST(SceneJson, DirectoryCannotBeRead) {
    const std::filesystem::path dir = tempPath("dir.json");
    std::filesystem::create_directories(dir);
    expectLoadError(dir, "cannot read: is a directory");
    std::filesystem::remove(dir);
}

TEST(SceneJson, FileOver256MiBIsRefused) {
    const std::filesystem::path file = tempPath("huge.json");
    writeFile(file, "");
    std::filesystem::resize_file(file, (std::uintmax_t{256} << 20) + 1);  // sparse: no disk used
    expectLoadError(file, "cannot read: larger than 256 MiB");
    std::filesystem::remove(file);
}

}  // namespace
}  // namespace umbra
