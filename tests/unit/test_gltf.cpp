// glTF (README "Meshes"): tiny files written by each test with base64 data-URI buffers,
// whose expected numbers follow from the file text by hand, and the sample models of
// scenes/models/gltf with their triangle counts.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "base/errors.h"
#include "encode_image.h"
#include "scene/framing.h"
#include "scene/gltf.h"
#include "scene/scene.h"
#include "support/gltf_builder.h"
#include "support/scene_builders.h"

namespace umbra {
namespace {

namespace fs = std::filesystem;

using test::faceNormal;
using test::near;

using test::base64;

// Little-endian bytes of a buffer.
struct Bytes {
    std::string data;
    template <typename T>
    Bytes& add(std::initializer_list<T> values) {
        for (T v : values) {
            char raw[sizeof(T)];
            std::memcpy(raw, &v, sizeof(T));
            data.append(raw, sizeof(T));
        }
        return *this;
    }
    std::string uri() const { return "data:application/octet-stream;base64," + base64(data); }
    std::string size() const { return std::to_string(data.size()); }
};

// The unit triangle (0,0,0), (1,0,0), (0,1,0) as buffer 0, view 0, accessor 0.
const Bytes& unitTriangle() {
    static const Bytes bytes = Bytes().add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});
    return bytes;
}

std::string triangleModel(const std::string& nodes, const std::string& roots,
                          const std::string& extra = "") {
    return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[)" + roots +
           R"(]}],"nodes":[)" + nodes +
           R"(],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
           R"("buffers":[{"byteLength":36,"uri":")" +
           unitTriangle().uri() +
           R"("}],"bufferViews":[{"buffer":0,"byteLength":36}],)"
           R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}])" +
           extra + "}";
}

class Gltf : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        folder = fs::temp_directory_path() /
                 (std::string("umbra-gltf-") + info->name() + "-" + std::to_string(getpid()));
        fs::remove_all(folder);
        fs::create_directories(folder);
    }
    void TearDown() override { fs::remove_all(folder); }

    fs::path write(const std::string& name, const std::string& text) {
        const fs::path path = folder / name;
        fs::create_directories(path.parent_path());
        std::ofstream(path, std::ios::binary) << text;
        return path;
    }

    GltfModel load(const std::string& text, const std::string& name = "model.gltf") {
        return loadGltf(write(name, text), [this](const std::string& w) { warnings.push_back(w); });
    }

    // The message of the InputError that loading gives; fails the test when there is none.
    std::string error(const std::string& text, const std::string& name = "model.gltf") {
        return test::inputError([&] { load(text, name); });
    }

    fs::path folder;
    std::vector<std::string> warnings;
};

TEST_F(Gltf, HierarchyComposesTrsAndMatrixFromTheRoot) {
    // node 0: translate (10,0,0), child 1: matrix = scale 2 then translate (0,0,5).
    // node 2: rotate 90 degrees about z, then translate (0,3,0).
    const GltfModel model = load(triangleModel(
        R"({"translation":[10,0,0],"children":[1]},)"
        R"({"matrix":[2,0,0,0, 0,2,0,0, 0,0,2,0, 0,0,5,1],"mesh":0},)"
        R"({"rotation":[0,0,0.70710678118654752,0.70710678118654752],"translation":[0,3,0],"mesh":0})",
        "0,2"));
    ASSERT_EQ(model.mesh.triangles.size(), 2u);
    const Triangle& a = model.mesh.triangles[0];
    EXPECT_TRUE(near(a.vertices[0], {10, 0, 5}));
    EXPECT_TRUE(near(a.vertices[1], {12, 0, 5}));
    EXPECT_TRUE(near(a.vertices[2], {10, 2, 5}));
    const Triangle& b = model.mesh.triangles[1];
    EXPECT_TRUE(near(b.vertices[0], {0, 3, 0}));
    EXPECT_TRUE(near(b.vertices[1], {0, 4, 0}));
    EXPECT_TRUE(near(b.vertices[2], {-1, 3, 0}));
    EXPECT_FALSE(a.normals.has_value());  // no NORMAL: face normals
    EXPECT_FALSE(model.camera.has_value());
    EXPECT_TRUE(model.lights.empty());
    // No material: the glTF default (white, metallic 1, roughness 1; shading.md §8).
    ASSERT_EQ(model.mesh.materials.size(), 1u);
    EXPECT_EQ(a.material, 0);
    EXPECT_TRUE(near(model.mesh.materials[0].diffuse, {1, 1, 1}));
    ASSERT_TRUE(model.mesh.materials[0].metallicRoughness.has_value());
    EXPECT_EQ(model.mesh.materials[0].metallicRoughness->metallic, 1.0f);
    EXPECT_EQ(model.mesh.materials[0].metallicRoughness->roughness, 1.0f);
    EXPECT_FALSE(model.mesh.materials[0].doubleSided);
    EXPECT_TRUE(warnings.empty());
}

TEST_F(Gltf, NegativeScaleKeepsTheFrontCounterClockwise) {
    const GltfModel model = load(triangleModel(R"({"scale":[-1,1,1],"mesh":0})", "0"));
    ASSERT_EQ(model.mesh.triangles.size(), 1u);
    const Triangle& t = model.mesh.triangles[0];
    EXPECT_TRUE(near(t.vertices[0], {0, 0, 0}));
    EXPECT_TRUE(near(t.vertices[1], {0, 1, 0}));
    EXPECT_TRUE(near(t.vertices[2], {-1, 0, 0}));
    EXPECT_TRUE(near(faceNormal(t), {0, 0, 1}));
}

// Five vertices along a zigzag, drawn with `mode`.
std::string fiveVertices(int mode) {
    const Bytes bytes = Bytes().add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0});
    return R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"mode":)" +
           std::to_string(mode) + R"(}]}],"buffers":[{"byteLength":60,"uri":")" + bytes.uri() +
           R"("}],"bufferViews":[{"buffer":0,"byteLength":60}],)"
           R"("accessors":[{"bufferView":0,"componentType":5126,"count":5,"type":"VEC3"}]})";
}

TEST_F(Gltf, StripAndFanCounts) {
    const GltfModel strip = load(fiveVertices(5), "strip.gltf");
    ASSERT_EQ(strip.mesh.triangles.size(), 3u);
    // The second triangle of a strip is (1, 3, 2): all three stay counter-clockwise.
    EXPECT_TRUE(near(strip.mesh.triangles[1].vertices[1], {1, 1, 0}));
    for (const Triangle& t : strip.mesh.triangles) EXPECT_TRUE(near(faceNormal(t), {0, 0, 1}));
    const GltfModel fan = load(fiveVertices(6), "fan.gltf");
    ASSERT_EQ(fan.mesh.triangles.size(), 3u);
    EXPECT_TRUE(near(fan.mesh.triangles[0].vertices[2], {0, 0, 0}));  // (1, 2, 0)
    EXPECT_EQ(load(fiveVertices(4), "list.gltf").mesh.triangles.size(), 1u);
    // Points and lines are skipped with one warning.
    EXPECT_EQ(load(fiveVertices(1), "lines.gltf").mesh.triangles.size(), 0u);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("lines.gltf: skipping point and line primitives"),
              std::string::npos);
}

// A quad (0,0), (1,0), (1,1), (0,1) with indices 0 1 2 0 2 3 of `componentType`.
std::string indexedQuad(int componentType, const Bytes& indices) {
    Bytes bytes = Bytes().add<float>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
    bytes.data += indices.data;
    return R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
           R"("buffers":[{"byteLength":)" +
           bytes.size() + R"(,"uri":")" + bytes.uri() +
           R"("}],"bufferViews":[{"buffer":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":)" +
           indices.size() +
           R"(}],"accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3"},)"
           R"({"bufferView":1,"componentType":)" +
           std::to_string(componentType) + R"(,"count":6,"type":"SCALAR"}]})";
}

TEST_F(Gltf, IndexTypes) {
    const Bytes u8 = Bytes().add<std::uint8_t>({0, 1, 2, 0, 2, 3});
    const Bytes u16 = Bytes().add<std::uint16_t>({0, 1, 2, 0, 2, 3});
    const Bytes u32 = Bytes().add<std::uint32_t>({0, 1, 2, 0, 2, 3});
    for (const auto& [type, bytes] :
         {std::pair{5121, u8}, std::pair{5123, u16}, std::pair{5125, u32}}) {
        const GltfModel model = load(indexedQuad(type, bytes), std::to_string(type) + ".gltf");
        ASSERT_EQ(model.mesh.triangles.size(), 2u) << type;
        EXPECT_TRUE(near(model.mesh.triangles[1].vertices[1], {1, 1, 0})) << type;
        EXPECT_TRUE(near(model.mesh.triangles[1].vertices[2], {0, 1, 0})) << type;
    }
}

TEST_F(Gltf, IndexPastTheVerticesIsAnError) {
    const std::string message =
        error(indexedQuad(5121, Bytes().add<std::uint8_t>({0, 1, 2, 0, 2, 4})));
    EXPECT_NE(message.find("model.gltf: mesh 0 primitive 0: index 4 is past its 4 vertices"),
              std::string::npos)
        << message;
}

TEST_F(Gltf, AccessorOutsideItsDataIsAnError) {
    // count 4 of 12 bytes in a view of 36 bytes.
    std::string text = triangleModel(R"({"mesh":0})", "0");
    text.replace(text.find("\"count\":3"), 9, "\"count\":4");
    std::string message = error(text);
    EXPECT_NE(message.find("reads past the end of buffer view 0"), std::string::npos) << message;
    // A view longer than its buffer.
    text = triangleModel(R"({"mesh":0})", "0");
    text.replace(text.find("\"byteLength\":36}]"), 17, "\"byteLength\":48}]");
    message = error(text, "view.gltf");
    EXPECT_NE(message.find("view.gltf: buffer view 0 points outside buffer 0"), std::string::npos)
        << message;
    // An accessor that is not there.
    text = triangleModel(R"({"mesh":0})", "0");
    text.replace(text.find("\"POSITION\":0"), 12, "\"POSITION\":7");
    message = error(text, "accessor.gltf");
    EXPECT_NE(message.find("names accessor 7, but the file has 1"), std::string::npos) << message;
}

TEST_F(Gltf, NoIndicesMeansSequential) {
    const Bytes bytes = Bytes().add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1});
    const GltfModel model = load(
        R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
        R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"buffers":[{"byteLength":72,"uri":")" +
        bytes.uri() +
        R"("}],"bufferViews":[{"buffer":0,"byteLength":72}],)"
        R"("accessors":[{"bufferView":0,"componentType":5126,"count":6,"type":"VEC3"}]})");
    ASSERT_EQ(model.mesh.triangles.size(), 2u);
    EXPECT_TRUE(near(model.mesh.triangles[1].vertices[0], {0, 0, 1}));
    EXPECT_TRUE(near(model.mesh.triangles[1].vertices[2], {0, 1, 1}));
}

TEST_F(Gltf, InterleavedAttributesAndNormals) {
    // position, normal, position, normal, ...: byteStride 24; the normals are not unit length.
    const Bytes bytes = Bytes().add<float>({0, 0, 0, 0, 0, 2, 1, 0, 0, 0, 3, 0, 0, 1, 0, 4, 0, 0});
    const GltfModel model = load(
        R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
        R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1}}]}],"buffers":[{"byteLength":72,"uri":")" +
        bytes.uri() +
        R"("}],"bufferViews":[{"buffer":0,"byteLength":72,"byteStride":24}],)"
        R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},)"
        R"({"bufferView":0,"byteOffset":12,"componentType":5126,"count":3,"type":"VEC3"}]})");
    ASSERT_EQ(model.mesh.triangles.size(), 1u);
    const Triangle& t = model.mesh.triangles[0];
    EXPECT_TRUE(near(t.vertices[1], {1, 0, 0}));
    EXPECT_TRUE(near(t.vertices[2], {0, 1, 0}));
    ASSERT_TRUE(t.normals.has_value());
    EXPECT_TRUE(near((*t.normals)[0], {0, 0, 1}));
    EXPECT_TRUE(near((*t.normals)[1], {0, 1, 0}));
    EXPECT_TRUE(near((*t.normals)[2], {1, 0, 0}));
}

TEST_F(Gltf, NormalizedAttribute) {
    // Unsigned bytes 255 and 51 read as 1 and 0.2 (KHR_mesh_quantization), 4-byte stride.
    const Bytes bytes = Bytes().add<std::uint8_t>({0, 0, 0, 0, 255, 0, 0, 0, 0, 51, 0, 0});
    const GltfModel model = load(
        R"({"asset":{"version":"2.0"},"extensionsRequired":["KHR_mesh_quantization"],)"
        R"("scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
        R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"buffers":[{"byteLength":12,"uri":")" +
        bytes.uri() +
        R"("}],"bufferViews":[{"buffer":0,"byteLength":12,"byteStride":4}],)"
        R"("accessors":[{"bufferView":0,"componentType":5121,"normalized":true,"count":3,"type":"VEC3"}]})");
    ASSERT_EQ(model.mesh.triangles.size(), 1u);
    EXPECT_TRUE(near(model.mesh.triangles[0].vertices[1], {1, 0, 0}));
    EXPECT_TRUE(near(model.mesh.triangles[0].vertices[2], {0, 0.2f, 0}));
}

TEST_F(Gltf, SparseAccessorReplacesElements) {
    // The unit triangle, and a sparse override of element 1 with (5, 0, 0).
    Bytes bytes = unitTriangle();
    bytes.add<std::uint16_t>({1, 0}).add<float>({5, 0, 0});
    const GltfModel model = load(
        R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
        R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"buffers":[{"byteLength":52,"uri":")" +
        bytes.uri() +
        R"("}],"bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":2},)"
        R"({"buffer":0,"byteOffset":40,"byteLength":12}],)"
        R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","sparse":{"count":1,)"
        R"("indices":{"bufferView":1,"componentType":5123},"values":{"bufferView":2}}}]})");
    ASSERT_EQ(model.mesh.triangles.size(), 1u);
    EXPECT_TRUE(near(model.mesh.triangles[0].vertices[0], {0, 0, 0}));
    EXPECT_TRUE(near(model.mesh.triangles[0].vertices[1], {5, 0, 0}));
    EXPECT_TRUE(near(model.mesh.triangles[0].vertices[2], {0, 1, 0}));
}

TEST_F(Gltf, NodeCycleIsAnError) {
    const std::string message =
        error(triangleModel(R"({"children":[1]},{"children":[0],"mesh":0})", "0"));
    EXPECT_NE(message.find("model.gltf: node 0 is its own ancestor"), std::string::npos) << message;
}

// README "Limits": the scene is visited recursively, so its depth is bounded (a chain of
// 100,000 nodes would overflow the stack).
TEST_F(Gltf, NodeTreesMoreThan1024DeepAreRefused) {
    const auto chain = [](int length) {
        std::string nodes;
        for (int i = 0; i + 1 < length; ++i) nodes += R"({"children":[)" + std::to_string(i + 1) + "]},";
        return nodes + R"({"mesh":0})";
    };
    EXPECT_EQ(load(triangleModel(chain(1024), "0")).mesh.triangles.size(), 1u);
    EXPECT_EQ(error(triangleModel(chain(100'000), "0")),
              (folder / "model.gltf").string() +
                  ": node 1024 is more than 1024 nodes deep in the node hierarchy");
}

// README "Limits": each light costs a shadow ray per hit; one light node instanced 65537
// times is refused.
TEST_F(Gltf, MoreThan65536PunctualLightsAreRefused) {
    const auto instances = [](int count) {
        std::string roots = "0";
        for (int i = 1; i < count; ++i) roots += ",1";
        return triangleModel(R"({"mesh":0},{"extensions":{"KHR_lights_punctual":{"light":0}}})",
                             roots,
                             R"(,"extensions":{"KHR_lights_punctual":{"lights":[{"type":"point"}]}})");
    };
    EXPECT_EQ(load(instances(65537)).lights.size(), 65536u);
    EXPECT_EQ(error(instances(65538)),
              (folder / "model.gltf").string() +
                  ": node 1: more than 65536 lights, umbra's limit (each costs a shadow ray per "
                  "hit)");
}

// README "Limits": tinygltf copies extras and extensions recursively; JSON nested 20,000 deep
// overflowed its stack (found by tests/fuzz's gltf target) and is refused before it parses.
TEST_F(Gltf, JsonNestedMoreThan512DeepIsRefused) {
    const auto nested = [](int depth) {
        return R"(,"extras":{"a":")" + std::string(600, '[') + R"(","b":)" +
               std::string(static_cast<std::size_t>(depth) - 2, '[') +
               std::string(static_cast<std::size_t>(depth) - 2, ']') + "}";
    };
    // 512 deep with the root and extras: brackets inside a string do not count.
    EXPECT_EQ(load(triangleModel(R"({"mesh":0})", "0", nested(512))).mesh.triangles.size(), 1u);
    const std::string refused =
        (folder / "model.gltf").string() + ": its JSON nests arrays and objects more than 512 deep";
    EXPECT_EQ(error(triangleModel(R"({"mesh":0})", "0", nested(20'000))), refused);
    EXPECT_EQ(error(triangleModel(R"({"mesh":0})", "0", nested(513))), refused);
}

std::string externalBuffer(const std::string& uri) {
    return R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"buffers":[{"byteLength":36,"uri":")" +
           uri +
           R"("}],"bufferViews":[{"buffer":0,"byteLength":36}],)"
           R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}]})";
}

TEST_F(Gltf, ExternalBufferInTheModelsFolder) {
    write("sub/tri.bin", unitTriangle().data);
    EXPECT_EQ(load(externalBuffer("tri.bin"), "sub/model.gltf").mesh.triangles.size(), 1u);
}

TEST_F(Gltf, BufferOutsideTheModelsFolderIsAnError) {
    write("outside.bin", unitTriangle().data);
    const std::string message = error(externalBuffer("../outside.bin"), "sub/model.gltf");
    EXPECT_NE(message.find("is outside the model's folder"), std::string::npos) << message;
}

TEST_F(Gltf, FolderUriIsAnError) {
    fs::create_directories(folder / "sub" / "data.bin");
    const std::string message = error(externalBuffer("data.bin"), "sub/model.gltf");
    EXPECT_NE(message.find("file \"data.bin\": cannot read: is a directory"), std::string::npos)
        << message;
}

TEST_F(Gltf, UnknownRequiredExtensionIsRefusedByName) {
    std::string text = triangleModel(R"({"mesh":0})", "0");
    text.insert(1, R"("extensionsRequired":["KHR_draco_mesh_compression"],)");
    const std::string message = error(text);
    EXPECT_NE(message.find("requires the glTF extension \"KHR_draco_mesh_compression\""),
              std::string::npos)
        << message;
}

TEST_F(Gltf, PunctualLightsArePlacedByTheirNodes) {
    // Node 1: at (1,2,3), turned 90 degrees about x: its -z becomes +y.
    const GltfModel model = load(triangleModel(
        R"({"mesh":0},{"translation":[1,2,3],"rotation":[0.70710678118654752,0,0,0.70710678118654752],)"
        R"("extensions":{"KHR_lights_punctual":{"light":0}}},)"
        R"({"translation":[0,5,0],"extensions":{"KHR_lights_punctual":{"light":1}}},)"
        R"({"extensions":{"KHR_lights_punctual":{"light":2}}})",
        "0,1,2,3",
        R"(,"extensions":{"KHR_lights_punctual":{"lights":[)"
        R"({"type":"spot","color":[1,0.5,0.25],"intensity":2,"range":10,"spot":{"innerConeAngle":0.5,"outerConeAngle":1.0}},)"
        R"({"type":"point"},{"type":"directional","intensity":3}]}})"));
    ASSERT_EQ(model.lights.size(), 3u);
    const Light& spot = model.lights[0];
    EXPECT_EQ(spot.type, LightType::Spot);
    EXPECT_TRUE(near(spot.position, {1, 2, 3}));
    EXPECT_TRUE(near(spot.direction, {0, 1, 0}));
    // shading.md §8: colour x intensity / pi.
    const float pi = 3.14159265358979f;
    EXPECT_TRUE(near(spot.diffuse, vec3(2, 1, 0.5f) / pi));
    EXPECT_TRUE(near(spot.specular, vec3(2, 1, 0.5f) / pi));
    EXPECT_TRUE(near(spot.attenuation, {0, 0, 1}));
    ASSERT_TRUE(spot.range.has_value());
    EXPECT_FLOAT_EQ(*spot.range, 10.0f);
    EXPECT_NEAR(spot.innerAngle, 28.6478898f, 1e-4);
    EXPECT_NEAR(spot.outerAngle, 57.2957795f, 1e-4);
    const Light& point = model.lights[1];
    EXPECT_EQ(point.type, LightType::Point);
    EXPECT_TRUE(near(point.position, {0, 5, 0}));
    EXPECT_FALSE(point.range.has_value());
    EXPECT_TRUE(near(point.diffuse, vec3(1.0f / pi)));
    const Light& sun = model.lights[2];
    EXPECT_EQ(sun.type, LightType::Directional);
    EXPECT_TRUE(near(sun.direction, {0, 0, -1}));
    EXPECT_TRUE(near(sun.diffuse, vec3(3.0f / pi)));
    // Rendered on its own, the file's lights replace the default rig.
    const Scene scene = gltfScene(model, "model.gltf");
    EXPECT_EQ(scene.lights.size(), 3u);
}

TEST_F(Gltf, FirstCameraOfTheScene) {
    const GltfModel model = load(triangleModel(
        R"({"mesh":0},{"translation":[0,0,10],"camera":0},{"camera":1})", "0,1,2",
        R"(,"cameras":[{"type":"perspective","perspective":{"yfov":0.8,"aspectRatio":2,"znear":0.1}},)"
        R"({"type":"orthographic","orthographic":{"xmag":1,"ymag":3,"znear":0.1,"zfar":100}}])"));
    ASSERT_TRUE(model.camera.has_value());
    const Camera& c = *model.camera;
    EXPECT_EQ(c.projection, Projection::Perspective);
    EXPECT_TRUE(near(c.position, {0, 0, 10}));
    EXPECT_TRUE(near(c.target, {0, 0, 9}));
    EXPECT_TRUE(near(c.up, {0, 1, 0}));
    EXPECT_NEAR(c.fov, 45.8366236f, 1e-4);
    EXPECT_EQ(c.width, 640);
    EXPECT_EQ(c.height, 320);
    const Scene scene = gltfScene(model, "model.gltf");
    EXPECT_TRUE(near(scene.camera.position, {0, 0, 10}));
    EXPECT_EQ(scene.lights.size(), 2u);  // no lights in the file: the default rig

    const GltfModel ortho = load(
        triangleModel(
            R"({"mesh":0},{"camera":0})", "0,1",
            R"(,"cameras":[{"type":"orthographic","orthographic":{"xmag":4,"ymag":3,"znear":0.1,"zfar":100}}])"),
        "ortho.gltf");
    ASSERT_TRUE(ortho.camera.has_value());
    EXPECT_EQ(ortho.camera->projection, Projection::Orthographic);
    EXPECT_FLOAT_EQ(ortho.camera->orthoHeight, 6.0f);
    EXPECT_EQ(ortho.camera->height, 480);  // aspect 4/3
}

TEST_F(Gltf, NoCameraIsFramed) {
    const fs::path file = write("model.gltf", triangleModel(R"({"mesh":0})", "0"));
    const Scene scene = loadScene(file, [](const std::string&) {});
    const Camera expected = framingCamera(triangleBounds(scene.triangles));
    EXPECT_TRUE(near(scene.camera.position, expected.position));
    EXPECT_TRUE(near(scene.camera.target, expected.target));
    EXPECT_EQ(scene.lights.size(), 2u);
    EXPECT_EQ(scene.triangles.size(), 1u);
}

TEST_F(Gltf, MaterialsKeepTheirMetallicRoughnessFactors) {
    std::string text = triangleModel(
        R"({"mesh":0})", "0",
        R"(,"materials":[{"pbrMetallicRoughness":{"baseColorFactor":[0.5,0.25,1,1],"metallicFactor":0,)"
        R"("roughnessFactor":0.5},"emissiveFactor":[1,0.5,0],)"
        R"("extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":4}}},)"
        R"({"pbrMetallicRoughness":{"baseColorFactor":[0.5,0.25,1,1],"metallicFactor":1,"roughnessFactor":0}}])");
    text.replace(text.find("\"POSITION\":0}"), 13, "\"POSITION\":0},\"material\":0");
    const GltfModel model = load(text);
    ASSERT_EQ(model.mesh.materials.size(), 2u);
    // shading.md §8 (v2): the backends derive D_M, S_M, shininess and k_r from these at every
    // hit, so that textures can vary them; v1's precomputed Phong values are gone.
    const Material& m = model.mesh.materials[0];
    EXPECT_TRUE(near(m.diffuse, {0.5f, 0.25f, 1}));
    ASSERT_TRUE(m.metallicRoughness.has_value());
    EXPECT_EQ(m.metallicRoughness->metallic, 0.0f);
    EXPECT_EQ(m.metallicRoughness->roughness, 0.5f);
    EXPECT_EQ(m.model, ShadingModel::Blinn);
    EXPECT_TRUE(near(m.emissive, {4, 2, 0}));
    const Material& metal = model.mesh.materials[1];
    EXPECT_TRUE(near(metal.diffuse, {0.5f, 0.25f, 1}));
    EXPECT_EQ(metal.metallicRoughness->metallic, 1.0f);
    EXPECT_EQ(metal.metallicRoughness->roughness, 0.0f);
    EXPECT_EQ(model.mesh.triangles[0].material, 0);
    EXPECT_TRUE(warnings.empty());
}

// ---- Texture coordinates, vertex colours and textures (shading.md §3a) ----------------------

// The unit triangle with TEXCOORD_0 (float), TEXCOORD_1 (normalized u16) and COLOR_0
// (normalized u8 RGBA, the last corner's alpha 102 = 0.4), one material with a base colour texture
// (set 0, clamp x mirror) and an emissive texture (set 1, no sampler: repeat) of the same image,
// `imageUri`.
std::string texturedModel(const std::string& imageUri,
                          const std::string& baseColorTexture = R"({"index":0,"texCoord":0})") {
    Bytes bytes;
    bytes.add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});
    bytes.add<float>({0, 0, 1, 0, 0, 1});
    bytes.add<std::uint16_t>({0, 0, 65535, 0, 0, 32768});
    bytes.add<std::uint8_t>({255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 51, 102});
    return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1,"TEXCOORD_1":2,)"
           R"("COLOR_0":3},"material":0}]}],)"
           R"("materials":[{"pbrMetallicRoughness":{"baseColorTexture":)" +
           baseColorTexture +
           R"(},"emissiveTexture":{"index":1,"texCoord":1},"emissiveFactor":[1,1,1]}],)"
           R"("textures":[{"source":0,"sampler":0},{"source":0}],)"
           R"("samplers":[{"wrapS":33071,"wrapT":33648}],"images":[{"uri":")" +
           imageUri +
           R"("}],)"
           R"("buffers":[{"byteLength":)" +
           bytes.size() + R"(,"uri":")" + bytes.uri() +
           R"("}],)"
           R"("bufferViews":[{"buffer":0,"byteLength":)" +
           bytes.size() +
           R"(}],)"
           R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},)"
           R"({"bufferView":0,"byteOffset":36,"componentType":5126,"count":3,"type":"VEC2"},)"
           R"({"bufferView":0,"byteOffset":60,"componentType":5123,"normalized":true,"count":3,"type":"VEC2"},)"
           R"({"bufferView":0,"byteOffset":72,"componentType":5121,"normalized":true,"count":3,"type":"VEC4"}]})";
}

const std::vector<std::uint8_t> kTwoTexels = {10, 20, 30, 255, 40, 50, 60, 128};

TEST_F(Gltf, TexcoordsColoursAndTexturesReachTheMesh) {
    write("tex.png", test::encodePng(2, 1, 4, kTwoTexels));
    const GltfModel model = load(texturedModel("tex.png"));
    ASSERT_EQ(model.mesh.triangles.size(), 1u);
    const Triangle& t = model.mesh.triangles[0];
    ASSERT_TRUE(t.texcoords[0]);
    EXPECT_EQ((*t.texcoords[0])[1], glm::vec2(1, 0));
    EXPECT_EQ((*t.texcoords[0])[2], glm::vec2(0, 1));
    ASSERT_TRUE(t.texcoords[1]);
    EXPECT_EQ((*t.texcoords[1])[1], glm::vec2(1, 0));
    EXPECT_NEAR((*t.texcoords[1])[2].y, 32768.0f / 65535.0f, 1e-7f);
    ASSERT_TRUE(t.colors);
    EXPECT_TRUE(near((*t.colors)[0], {1, 0, 0}, 1e-7f));
    EXPECT_TRUE(near((*t.colors)[2], {0, 0, 0.2f}, 1e-7f));
    ASSERT_TRUE(t.alphas);  // shading.md §2a: the vertex colour's alpha is coverage
    EXPECT_EQ((*t.alphas)[0], 1.0f);
    EXPECT_EQ((*t.alphas)[1], 1.0f);
    EXPECT_NEAR((*t.alphas)[2], 0.4f, 1e-7f);

    ASSERT_EQ(model.mesh.images.size(), 1u);  // two textures, one image decoded once
    EXPECT_EQ(model.mesh.images[0].width, 2);
    EXPECT_EQ(model.mesh.images[0].rgba, kTwoTexels);
    ASSERT_EQ(model.mesh.textures.size(), 2u);
    EXPECT_EQ(model.mesh.textures[0].wrapS, Wrap::Clamp);
    EXPECT_EQ(model.mesh.textures[0].wrapT, Wrap::Mirror);
    EXPECT_EQ(model.mesh.textures[1].wrapS, Wrap::Repeat);
    EXPECT_EQ(model.mesh.textures[1].wrapT, Wrap::Repeat);
    const Material& m = model.mesh.materials[0];
    EXPECT_EQ(m.diffuseTexture.texture, 0);
    EXPECT_EQ(m.diffuseTexture.texCoord, 0);
    EXPECT_EQ(m.emissiveTexture.texture, 1);
    EXPECT_EQ(m.emissiveTexture.texCoord, 1);
    EXPECT_TRUE(near(m.diffuse, vec3(1.0f)));  // the default baseColorFactor
    EXPECT_TRUE(warnings.empty()) << warnings[0];
}

TEST_F(Gltf, NegativeScaleSwapsTexcoordsAndColoursWithTheCorners) {
    write("tex.png", test::encodePng(2, 1, 4, kTwoTexels));
    std::string text = texturedModel("tex.png");
    text.replace(text.find(R"({"mesh":0})"), 10, R"({"mesh":0,"scale":[-1,1,1]})");
    const Triangle t = load(text).mesh.triangles[0];
    EXPECT_TRUE(near(t.vertices[1], {0, 1, 0}));  // corners 1 and 2 swapped
    EXPECT_EQ((*t.texcoords[0])[1], glm::vec2(0, 1));
    EXPECT_TRUE(near((*t.colors)[1], {0, 0, 0.2f}, 1e-7f));
    EXPECT_NEAR((*t.alphas)[1], 0.4f, 1e-7f);
    EXPECT_EQ((*t.alphas)[2], 1.0f);
}

// The unit triangle with a float COLOR_0 of `type` (VEC3 or VEC4) holding `values`.
std::string colouredTriangle(const std::string& type, std::initializer_list<float> values) {
    Bytes bytes;
    bytes.add<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});
    bytes.add<float>(values);
    return R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"COLOR_0":1}}]}],)"
           R"("buffers":[{"byteLength":)" +
           bytes.size() + R"(,"uri":")" + bytes.uri() + R"("}],)" +
           R"("bufferViews":[{"buffer":0,"byteLength":)" + bytes.size() + R"(}],)" +
           R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},)"
           R"({"bufferView":0,"byteOffset":36,"componentType":5126,"count":3,"type":")" +
           type + R"("}]})";
}

TEST_F(Gltf, Vec4ColourAlphaIsClampedLikeTheColours) {
    const Triangle t =
        load(colouredTriangle("VEC4", {1, 0, 0, 1.5f, 0, 1, 0, 0.25f, 0, 0, 2, -0.5f}))
            .mesh.triangles[0];
    ASSERT_TRUE(t.colors);
    EXPECT_EQ((*t.colors)[2], vec3(0, 0, 1));  // 2 clamped
    ASSERT_TRUE(t.alphas);
    EXPECT_EQ((*t.alphas)[0], 1.0f);  // 1.5
    EXPECT_EQ((*t.alphas)[1], 0.25f);
    EXPECT_EQ((*t.alphas)[2], 0.0f);  // -0.5
}

TEST_F(Gltf, Vec3ColourOrNoColourHasNoAlpha) {
    const Triangle rgb =
        load(colouredTriangle("VEC3", {1, 0, 0, 0, 1, 0, 0, 0, 1})).mesh.triangles[0];
    EXPECT_TRUE(rgb.colors);
    EXPECT_FALSE(rgb.alphas);
    const Triangle plain = load(triangleModel(R"({"mesh":0})", "0")).mesh.triangles[0];
    EXPECT_FALSE(plain.colors);
    EXPECT_FALSE(plain.alphas);
}

TEST_F(Gltf, DataUriImagesDecodeToo) {
    const std::string png = test::encodePng(2, 1, 4, kTwoTexels);
    const GltfModel model = load(texturedModel("data:image/png;base64," + base64(png)));
    ASSERT_EQ(model.mesh.images.size(), 1u);
    EXPECT_EQ(model.mesh.images[0].rgba, kTwoTexels);
}

TEST_F(Gltf, ImageUrisArePercentDecodedAndPlusStaysPlus) {
    write("a+b c.png", test::encodePng(2, 1, 4, kTwoTexels));
    const GltfModel model = load(texturedModel("a+b%20c.png"));
    ASSERT_EQ(model.mesh.images.size(), 1u);
    EXPECT_EQ(model.mesh.images[0].rgba, kTwoTexels);
    const std::string message = error(texturedModel("a%zz.png"));
    EXPECT_NE(message.find("image URI \"a%zz.png\" has a bad percent escape"), std::string::npos)
        << message;
}

TEST_F(Gltf, BadImagesAreOneLineErrorsNamingThem) {
    write("junk.png", "not a picture");
    std::string message = error(texturedModel("junk.png"));
    EXPECT_NE(message.find("images[0] \"junk.png\": cannot decode the texture"), std::string::npos)
        << message;

    message = error(texturedModel("missing.png"));
    EXPECT_NE(message.find("\"missing.png\": cannot read: No such file or directory"),
              std::string::npos)
        << message;

    write("../outside.png", test::encodePng(2, 1, 4, kTwoTexels));
    message = error(texturedModel("../outside.png"));
    EXPECT_NE(message.find("is outside the model's folder"), std::string::npos) << message;
    fs::remove(folder / "../outside.png");

    fs::create_directories(folder / "folder.png");
    message = error(texturedModel("folder.png"));
    EXPECT_NE(message.find("\"folder.png\": cannot read: is a directory"), std::string::npos)
        << message;

    write("tex.png", test::encodePng(2, 1, 4, kTwoTexels));
    message = error(texturedModel("tex.png", R"({"index":7})"));
    EXPECT_NE(message.find("names texture 7, but the file has 2"), std::string::npos) << message;
}

TEST_F(Gltf, TexcoordSetsBeyondOneAreIgnoredWithAWarning) {
    write("tex.png", test::encodePng(2, 1, 4, kTwoTexels));
    const GltfModel model = load(texturedModel("tex.png", R"({"index":0,"texCoord":2})"));
    EXPECT_EQ(model.mesh.materials[0].diffuseTexture.texture, -1);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("TEXCOORD_2"), std::string::npos) << warnings[0];
}

TEST_F(Gltf, JsonMeshObjectUsesTransformAndIgnoresLights) {
    write("tri.gltf",
          triangleModel(R"({"mesh":0},{"extensions":{"KHR_lights_punctual":{"light":0}}})", "0,1",
                        R"(,"extensions":{"KHR_lights_punctual":{"lights":[{"type":"point"}]}})"));
    const fs::path scene = write("scene.json", R"({
        "camera": {"position": [0, 0, 5], "target": [0, 0, 0]},
        "materials": {"red": {"diffuse": [1, 0, 0]}},
        "lights": [],
        "objects": [{"type": "mesh", "file": "tri.gltf", "transform": {"translate": [0, 0, 1]},
                     "material": "red"}]})");
    const Scene loaded = loadScene(scene, [](const std::string&) {});
    ASSERT_EQ(loaded.triangles.size(), 1u);
    EXPECT_TRUE(near(loaded.triangles[0].vertices[1], {1, 0, 1}));
    EXPECT_TRUE(loaded.lights.empty());
    EXPECT_EQ(loaded.materials.size(), 1u);
    EXPECT_EQ(loaded.triangles[0].material, 0);
}

// ---- The sample models -------------------------------------------------------------------

struct Sample {
    const char* path;
    std::size_t triangles;
    std::size_t lights;
    bool camera;
};

TEST(GltfSamples, LoadWithTheirTriangleCounts) {
    // Counts: index (or POSITION) count / 3 per TRIANGLES primitive, n - 2 per strip or fan,
    // summed over every node instance of the default scene.
    const Sample samples[] = {
        {"Box/glTF/Box.gltf", 12, 0, false},
        {"Box/glTF-Binary/Box.glb", 12, 0, false},
        {"Box/glTF-Embedded/Box.gltf", 12, 0, false},
        {"BoxInterleaved/glTF/BoxInterleaved.gltf", 12, 0, false},
        {"Duck/glTF/Duck.gltf", 4212, 0, true},
        {"SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf", 12, 0, false},
        {"MeshPrimitiveModes/glTF/MeshPrimitiveModes.gltf", 16, 0, false},
        {"Cameras/glTF/Cameras.gltf", 2, 0, true},
        {"LightsPunctualLamp/glTF/LightsPunctualLamp.gltf", 6000, 5, false},
        {"NegativeScaleTest/glTF/NegativeScaleTest.gltf", 7724, 0, false},
    };
    for (const Sample& sample : samples) {
        const std::string file =
            std::string(UMBRA_SOURCE_DIR) + "/scenes/models/gltf/" + sample.path;
        GltfModel model;
        ASSERT_NO_THROW(model = loadGltf(file, [](const std::string&) {})) << sample.path;
        EXPECT_EQ(model.mesh.triangles.size(), sample.triangles) << sample.path;
        EXPECT_EQ(model.lights.size(), sample.lights) << sample.path;
        EXPECT_EQ(model.camera.has_value(), sample.camera) << sample.path;
        for (const Triangle& t : model.mesh.triangles) {
            ASSERT_GE(t.material, 0) << sample.path;
            ASSERT_LT(static_cast<std::size_t>(t.material), model.mesh.materials.size())
                << sample.path;
        }
        EXPECT_NO_THROW(loadScene(file, [](const std::string&) {})) << sample.path;
    }
}

TEST(GltfModels, IridescenceSuzanneGlbIsRefusedForItsRequiredExtension) {
    const std::string file =
        std::string(UMBRA_SOURCE_DIR) +
        "/scenes/models/gltf/IridescenceSuzanne/glTF-Binary/IridescenceSuzanne.glb";
    try {
        loadGltf(file, [](const std::string&) {});
        ADD_FAILURE() << "loaded";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()),
                  file +
                      ": requires the glTF extension \"KHR_materials_iridescence\", which umbra "
                      "does not implement");
    }
}

}  // namespace
}  // namespace umbra
