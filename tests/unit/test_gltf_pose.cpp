// The pose of a glTF model (README "Skins, morph targets and animation"): TANGENT, morph
// targets, skins, animation samples, and the choice of scene and camera, on tiny files whose
// expected numbers follow from their text by hand; every bad index or count is one line.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "scene/gltf.h"
#include "scene/gltf_accessors.h"
#include "scene/gltf_animation.h"
#include "scene/scene.h"
#include "support/gltf_builder.h"
#include "support/scene_builders.h"

namespace umbra {
namespace {

namespace fs = std::filesystem;

using test::GltfBuilder;
using test::kFloat;
using test::kShort;
using test::kUnsignedByte;
using test::kUnsignedShort;
using test::near;

const double kHalfSqrt2 = std::sqrt(0.5);
// A quaternion (x y z w) of 90 degrees about z, as JSON.
const std::string kQuarterTurnZ = "[0,0,0.70710678118654752,0.70710678118654752]";

class GltfPose : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        folder = fs::temp_directory_path() /
                 (std::string("umbra-gltf-pose-") + info->name() + "-" + std::to_string(getpid()));
        fs::remove_all(folder);
        fs::create_directories(folder);
    }
    void TearDown() override { fs::remove_all(folder); }

    fs::path write(const std::string& name, const std::string& text) {
        const fs::path path = folder / name;
        std::ofstream(path, std::ios::binary) << text;
        return path;
    }

    GltfModel load(const std::string& text, const GltfOptions& options = {}) {
        return loadGltf(
            write("model.gltf", text), [this](const std::string& w) { warnings.push_back(w); },
            options);
    }

    // The message of the InputError that loading gives, checked to be one line naming the
    // file; fails the test when there is none.
    std::string error(const std::string& text, const GltfOptions& options = {}) {
        try {
            load(text, options);
        } catch (const InputError& e) {
            const std::string message = e.what();
            EXPECT_EQ(message.find('\n'), std::string::npos) << message;
            EXPECT_EQ(message.find((folder / "model.gltf").string() + ": "), 0u) << message;
            return message;
        }
        ADD_FAILURE() << "no error";
        return {};
    }

    fs::path folder;
    std::vector<std::string> warnings;
};

#define EXPECT_MESSAGE(message, fragment) \
    EXPECT_NE((message).find(fragment), std::string::npos) << (message)

// ---- TANGENT ---------------------------------------------------------------------------------

// The triangle (0,0,0), (1,0,0), (0,1,0) facing +z, with tangents of `tangentType` holding
// `tangents`, instanced by `nodes`.
template <typename T>
std::string tangentModel(std::initializer_list<T> tangents, int tangentType,
                         const std::string& tangentExtra, const std::string& nodes,
                         const std::string& roots, std::size_t count = 3,
                         const std::string& type = "VEC4") {
    GltfBuilder b;
    b.accessor<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3", 3);
    b.accessor<float>({0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
    b.accessor<T>(tangents, tangentType, type, count, tangentExtra);
    return b.file(
        R"("scenes":[{"nodes":[)" + roots + R"(]}],"nodes":[)" + nodes +
        R"(],"meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1,"TANGENT":2}}]}])");
}

TEST_F(GltfPose, TangentsAreNormalizedAndTurnWithTheirNode) {
    const GltfModel model = load(
        tangentModel<float>({1, 0, 0, 1, 2, 0, 0, -1, 0, 3, 0, 1}, kFloat, "",
                            R"({"mesh":0},{"mesh":0,"rotation":)" + kQuarterTurnZ + "}", "0,1"));
    ASSERT_EQ(model.mesh.triangles.size(), 2u);
    const Triangle& still = model.mesh.triangles[0];
    ASSERT_TRUE(still.tangents);
    EXPECT_EQ((*still.tangents)[0], vec4(1, 0, 0, 1));
    EXPECT_EQ((*still.tangents)[1], vec4(1, 0, 0, -1));  // (2,0,0) normalized, w kept
    EXPECT_EQ((*still.tangents)[2], vec4(0, 1, 0, 1));
    // Turned 90 degrees about z: x becomes y, y becomes -x; w stays.
    const Triangle& turned = model.mesh.triangles[1];
    ASSERT_TRUE(turned.tangents);
    EXPECT_TRUE(near(vec3((*turned.tangents)[0]), {0, 1, 0}));
    EXPECT_TRUE(near(vec3((*turned.tangents)[1]), {0, 1, 0}));
    EXPECT_EQ((*turned.tangents)[1].w, -1.0f);
    EXPECT_TRUE(near(vec3((*turned.tangents)[2]), {-1, 0, 0}));
    EXPECT_EQ((*turned.tangents)[2].w, 1.0f);
}

TEST_F(GltfPose, MirroringNodeNegatesTangentSignsAndSwapsThemWithTheCorners) {
    const GltfModel model = load(tangentModel<float>({1, 0, 0, 1, 1, 0, 0, -1, 0, 1, 0, 1}, kFloat,
                                                     "", R"({"mesh":0,"scale":[-1,1,1]})", "0"));
    ASSERT_EQ(model.mesh.triangles.size(), 1u);
    const Triangle& t = model.mesh.triangles[0];
    ASSERT_TRUE(t.tangents);
    EXPECT_TRUE(near(t.vertices[1], {0, 1, 0}));  // corners 1 and 2 swapped
    EXPECT_EQ((*t.tangents)[0], vec4(-1, 0, 0, -1));
    EXPECT_EQ((*t.tangents)[1], vec4(0, 1, 0, -1));  // corner 2's (0,1,0,+1)
    EXPECT_EQ((*t.tangents)[2], vec4(-1, 0, 0, 1));  // corner 1's (1,0,0,-1)
}

TEST_F(GltfPose, NormalizedShortTangentsAndNoTangent) {
    const GltfModel model = load(
        tangentModel<std::int16_t>({0, 32767, 0, 32767, 0, 32767, 0, -32767, 0, 32767, 0, 32767},
                                   kShort, R"("normalized":true)", R"({"mesh":0})", "0"));
    const Triangle& t = model.mesh.triangles[0];
    ASSERT_TRUE(t.tangents);
    EXPECT_EQ((*t.tangents)[0], vec4(0, 1, 0, 1));
    EXPECT_EQ((*t.tangents)[1], vec4(0, 1, 0, -1));
    // A zero tangent: none for the triangle (a normal map derives one, shading.md §3b).
    const GltfModel zero = load(tangentModel<float>({0, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1}, kFloat,
                                                    "", R"({"mesh":0})", "0"));
    EXPECT_FALSE(zero.mesh.triangles[0].tangents);
}

TEST_F(GltfPose, BadTangentsAreOneLineErrors) {
    EXPECT_MESSAGE(
        error(tangentModel<float>({1, 0, 0, 1, 1, 0, 0, 1}, kFloat, "", R"({"mesh":0})", "0", 2)),
        "mesh 0 primitive 0: TANGENT and POSITION have different counts");
    EXPECT_MESSAGE(error(tangentModel<float>({1, 0, 0, 1, 0, 0, 1, 0, 0}, kFloat, "",
                                             R"({"mesh":0})", "0", 3, "VEC3")),
                   "accessor 2 (TANGENT) must have 4 components");
    EXPECT_MESSAGE(error(tangentModel<std::uint8_t>(
                       {255, 0, 0, 255, 255, 0, 0, 255, 255, 0, 0, 255}, kUnsignedByte,
                       R"("normalized":true)", R"({"mesh":0})", "0")),
                   "TANGENT must be float or normalized signed byte or short");
    // Four elements in a view of three: refused before anything is read.
    EXPECT_MESSAGE(error(tangentModel<float>({1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1}, kFloat, "",
                                             R"({"mesh":0})", "0", 4)),
                   "accessor 2 (TANGENT) reads past the end of buffer view 2");
    std::string text =
        tangentModel<float>({1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1}, kFloat, "", R"({"mesh":0})", "0");
    text.replace(text.find("\"TANGENT\":2"), 11, "\"TANGENT\":9");
    EXPECT_MESSAGE(error(text), "TANGENT names accessor 9, but the file has 3");
    text = tangentModel<float>({1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, NAN}, kFloat, "", R"({"mesh":0})",
                               "0");
    EXPECT_MESSAGE(error(text), "a TANGENT value is not a finite number");
}

// ---- Morph targets ---------------------------------------------------------------------------

// The triangle (0,0,0), (1,0,0), (0,1,0) with normals +z and tangents +x, and one morph target
// moving POSITION by (0,0,2), (2,0,0), (0,0,0), NORMAL by (1,0,-1) and TANGENT by (0,2,0) at
// every corner; then `more` targets. `mesh` and `node` are extra JSON members of each.
std::string morphModel(const std::string& mesh, const std::string& node,
                       GltfBuilder b = GltfBuilder(), const std::string& more = "") {
    const int p = b.accessor<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3", 3);
    const int n = b.accessor<float>({0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
    const int t = b.accessor<float>({1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1}, kFloat, "VEC4", 3);
    const int dp = b.accessor<float>({0, 0, 2, 2, 0, 0, 0, 0, 0}, kFloat, "VEC3", 3);
    const int dn = b.accessor<float>({1, 0, -1, 1, 0, -1, 1, 0, -1}, kFloat, "VEC3", 3);
    const int dt = b.accessor<float>({0, 2, 0, 0, 2, 0, 0, 2, 0}, kFloat, "VEC3", 3);
    const auto s = [](int i) { return std::to_string(i); };
    return b.file(R"("scenes":[{"nodes":[0]}],"nodes":[{"mesh":0)" + node +
                  R"(}],"meshes":[{"primitives":[{"attributes":{"POSITION":)" + s(p) +
                  R"(,"NORMAL":)" + s(n) + R"(,"TANGENT":)" + s(t) +
                  R"(},"targets":[{"POSITION":)" + s(dp) + R"(,"NORMAL":)" + s(dn) +
                  R"(,"TANGENT":)" + s(dt) + "}" + more + "]}]" + mesh + "}]");
}

TEST_F(GltfPose, MorphTargetAtHalfWeightMovesEveryAttribute) {
    const GltfModel model = load(morphModel(R"(,"weights":[0.5])", ""));
    ASSERT_EQ(model.mesh.triangles.size(), 1u);
    const Triangle& t = model.mesh.triangles[0];
    EXPECT_EQ(t.vertices[0], vec3(0, 0, 1));
    EXPECT_EQ(t.vertices[1], vec3(2, 0, 0));
    EXPECT_EQ(t.vertices[2], vec3(0, 1, 0));
    ASSERT_TRUE(t.normals);  // (0,0,1) + 0.5 (1,0,-1) = (0.5, 0, 0.5), normalized
    EXPECT_TRUE(near((*t.normals)[1], vec3(kHalfSqrt2, 0, kHalfSqrt2)));
    ASSERT_TRUE(t.tangents);  // (1,0,0) + 0.5 (0,2,0) = (1, 1, 0), normalized; w stays
    EXPECT_TRUE(near(vec3((*t.tangents)[2]), vec3(kHalfSqrt2, kHalfSqrt2, 0)));
    EXPECT_EQ((*t.tangents)[2].w, 1.0f);
}

TEST_F(GltfPose, NodeWeightsWinOverTheMeshsAndNoneMeansZero) {
    const Triangle node =
        load(morphModel(R"(,"weights":[0.5])", R"(,"weights":[0.25])")).mesh.triangles[0];
    EXPECT_EQ(node.vertices[0], vec3(0, 0, 0.5f));
    EXPECT_EQ(node.vertices[1], vec3(1.5f, 0, 0));
    const Triangle none = load(morphModel("", "")).mesh.triangles[0];
    EXPECT_EQ(none.vertices[0], vec3(0, 0, 0));
    EXPECT_EQ(none.vertices[1], vec3(1, 0, 0));
    EXPECT_EQ((*none.normals)[0], vec3(0, 0, 1));
}

TEST_F(GltfPose, SparseMorphTargetAddsToItsOwnVertices) {
    // Target 1: no buffer view, only vertex 2 moved by (0, 3, 0); weights 0.5 and 1.
    GltfBuilder b;
    const int indices = b.view<std::uint16_t>({2, 0});
    const int values = b.view<float>({0, 3, 0});
    const int sparse = b.raw(
        R"({"componentType":5126,"count":3,"type":"VEC3","sparse":{"count":1,"indices":{"bufferView":)" +
        std::to_string(indices) + R"(,"componentType":5123},"values":{"bufferView":)" +
        std::to_string(values) + "}}}");
    const Triangle t = load(morphModel(R"(,"weights":[0.5,1])", "", b,
                                       R"(,{"POSITION":)" + std::to_string(sparse) + "}"))
                           .mesh.triangles[0];
    EXPECT_EQ(t.vertices[0], vec3(0, 0, 1));
    EXPECT_EQ(t.vertices[1], vec3(2, 0, 0));
    EXPECT_EQ(t.vertices[2], vec3(0, 4, 0));
}

TEST_F(GltfPose, BadMorphTargetsAreOneLineErrors) {
    EXPECT_MESSAGE(error(morphModel(R"(,"weights":[0.5])", R"(,"weights":[1,1])")),
                   "node 0 gives 2 weights, but mesh 0 has 1 morph target");
    EXPECT_MESSAGE(error(morphModel(R"(,"weights":[0.5,0.5])", "")),
                   "mesh 0 gives 2 weights, but mesh 0 has 1 morph target");
    std::string text = morphModel("", "");
    // Accessor 3 (the POSITION displacements) with 2 elements, not 3.
    text.replace(text.find(R"("count":3,"type":"VEC3"},{"bufferView":4)"), 9, R"("count":2)");
    EXPECT_MESSAGE(error(text),
                   "mesh 0 primitive 0: morph target 0 POSITION and POSITION have different "
                   "counts (2 and 3)");
    text = morphModel("", "");
    text.replace(text.find(R"("targets":[{"POSITION":3)"), 24, R"("targets":[{"POSITION":9)");
    EXPECT_MESSAGE(error(text), "morph target 0 POSITION names accessor 9, but the file has 6");
    // A sparse index past the accessor's 3 elements.
    GltfBuilder b;
    const int indices = b.view<std::uint16_t>({5, 0});
    const int values = b.view<float>({0, 3, 0});
    const int sparse = b.raw(
        R"({"componentType":5126,"count":3,"type":"VEC3","sparse":{"count":1,"indices":{"bufferView":)" +
        std::to_string(indices) + R"(,"componentType":5123},"values":{"bufferView":)" +
        std::to_string(values) + "}}}");
    EXPECT_MESSAGE(error(morphModel(R"(,"weights":[0.5,1])", "", b,
                                    R"(,{"POSITION":)" + std::to_string(sparse) + "}")),
                   "sparse index 5 is past its 3 elements");
}

// ---- Skins -----------------------------------------------------------------------------------

// The triangle (0,0,0), (1,0,0), (1,1,0), normals +z, +z, +x, skinned by joint 0 (node 1, at
// the origin) and joint 1 (node 2, its child: at (0,1,0) turned 90 degrees about z, bound at
// (0,1,0) by the inverse bind matrix "translate by (0,-1,0)"): vertex 0 wholly by joint 0,
// vertex 1 by both (`weights1` of the second vertex), vertex 2 wholly by joint 1. The skinned
// node 0 is moved by (100, 0, 0), which glTF ignores. `skinExtra` adds to the skin.
template <typename J, typename W>
std::string skinModel(int jointType, std::initializer_list<J> joints, int weightType,
                      std::initializer_list<W> weights, const std::string& weightExtra = "",
                      const std::string& skinExtra = "", std::size_t weightCount = 3,
                      std::size_t inverseBindCount = 2, const std::string& members = "") {
    GltfBuilder b;
    b.accessor<float>({0, 0, 0, 1, 0, 0, 1, 1, 0}, kFloat, "VEC3", 3);
    b.accessor<float>({0, 0, 1, 0, 0, 1, 1, 0, 0}, kFloat, "VEC3", 3);
    b.accessor<J>(joints, jointType, "VEC4", 3);
    b.accessor<W>(weights, weightType, "VEC4", weightCount, weightExtra);
    b.accessor<float>({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0,  0, 1,  //
                       1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1},
                      kFloat, "MAT4", inverseBindCount);
    // For an animation of joint 1: key times 0 and 1, rotations from none to 90 degrees.
    const auto h = static_cast<float>(kHalfSqrt2);
    b.accessor<float>({0, 1}, kFloat, "SCALAR", 2);
    b.accessor<float>({0, 0, 0, 1, 0, 0, h, h}, kFloat, "VEC4", 2);
    return b.file(
        members +
        R"("scenes":[{"nodes":[0,1]}],"nodes":[{"mesh":0,"skin":0,"translation":[100,0,0]},)"
        R"({"children":[2]},{"translation":[0,1,0],"rotation":)" +
        kQuarterTurnZ +
        R"(}],"meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1,"JOINTS_0":2,"WEIGHTS_0":3}}]}],)"
        R"("skins":[{"joints":[1,2],"inverseBindMatrices":4)" +
        skinExtra + "}]");
}

// Joint 1's matrix is T(0,1,0) R T(0,-1,0): (1,0,0) goes to (1,2,0) and (1,1,0) to (0,2,0).
void expectTwoJointPose(const GltfModel& model, float y1, const std::string& what) {
    ASSERT_EQ(model.mesh.triangles.size(), 1u) << what;
    const Triangle& t = model.mesh.triangles[0];
    EXPECT_TRUE(near(t.vertices[0], {0, 0, 0})) << what;
    EXPECT_TRUE(near(t.vertices[1], {1, y1, 0})) << what;  // between (1,0,0) and (1,2,0)
    EXPECT_TRUE(near(t.vertices[2], {0, 2, 0})) << what;
    ASSERT_TRUE(t.normals) << what;
    EXPECT_TRUE(near((*t.normals)[0], {0, 0, 1})) << what;
    EXPECT_TRUE(near((*t.normals)[1], {0, 0, 1})) << what;
    EXPECT_TRUE(near((*t.normals)[2], {0, 1, 0})) << what;  // +x turned with joint 1
}

TEST_F(GltfPose, TwoJointSkinAtItsPoseWithEachJointAndWeightType) {
    const std::initializer_list<float> floatWeights = {1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0};
    expectTwoJointPose(
        load(skinModel<std::uint8_t, float>(kUnsignedByte, {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0},
                                            kFloat, floatWeights)),
        1.0f, "u8 joints, float weights");
    expectTwoJointPose(
        load(skinModel<std::uint16_t, float>(kUnsignedShort, {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0},
                                             kFloat, floatWeights)),
        1.0f, "u16 joints, float weights");
    // Normalized u8 weights 128/255 and 127/255 (sum 1): y = 2 * 127/255.
    expectTwoJointPose(load(skinModel<std::uint8_t, std::uint8_t>(
                           kUnsignedByte, {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, kUnsignedByte,
                           {255, 0, 0, 0, 128, 127, 0, 0, 255, 0, 0, 0}, R"("normalized":true)")),
                       2.0f * 127.0f / 255.0f, "u8 joints, normalized u8 weights");
    expectTwoJointPose(
        load(skinModel<std::uint16_t, std::uint16_t>(
            kUnsignedShort, {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, kUnsignedShort,
            {65535, 0, 0, 0, 32768, 32767, 0, 0, 65535, 0, 0, 0}, R"("normalized":true)")),
        2.0f * 32767.0f / 65535.0f, "u16 joints, normalized u16 weights");
}

// The same skin with float weights and u8 joints `joints`, as a function of a few parts.
std::string plainSkin(std::initializer_list<std::uint8_t> joints = {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0,
                                                                    0},
                      const std::string& skinExtra = "", std::size_t weightCount = 3,
                      std::size_t inverseBindCount = 2, const std::string& members = "") {
    return skinModel<std::uint8_t, float>(kUnsignedByte, joints, kFloat,
                                          {1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0}, "", skinExtra,
                                          weightCount, inverseBindCount, members);
}

TEST_F(GltfPose, SkinWithoutInverseBindMatricesUsesIdentities) {
    std::string text = plainSkin();
    text.replace(text.find(R"(,"inverseBindMatrices":4)"), 24, "");
    // Joint 1's matrix is then T(0,1,0) R: (1,1,0) goes to (-1,2,0).
    const Triangle t = load(text).mesh.triangles[0];
    EXPECT_TRUE(near(t.vertices[2], {-1, 2, 0}));
}

TEST_F(GltfPose, BadSkinsAreOneLineErrors) {
    EXPECT_MESSAGE(error(plainSkin({0, 0, 0, 0, 0, 1, 0, 0, 2, 0, 0, 0})),
                   "mesh 0 primitive 0: JOINTS_0 names joint 2, but skin 0 has 2 joints");
    EXPECT_MESSAGE(error(plainSkin({0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, "", 2)),
                   "WEIGHTS_0 and JOINTS_0 have different counts (2 and 3)");
    EXPECT_MESSAGE(error(plainSkin({0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, "", 3, 1)),
                   "skin 0 inverseBindMatrices has 1 matrix for 2 joints");
    std::string text = plainSkin();
    text.replace(text.find(R"("joints":[1,2])"), 14, R"("joints":[1,9])");
    EXPECT_MESSAGE(error(text), "skin 0 names joint node 9, but the file has 3 nodes");
    text = plainSkin();
    text.replace(text.find(R"("skin":0)"), 8, R"("skin":3)");
    EXPECT_MESSAGE(error(text), "node 0 names skin 3, but the file has 1");
    text = plainSkin();
    text.replace(text.find(R"(,"WEIGHTS_0":3)"), 14, "");
    EXPECT_MESSAGE(error(text), "is skinned (skin 0) but has no JOINTS_0 and WEIGHTS_0");
    text = plainSkin();
    text.replace(text.find(R"("WEIGHTS_0":3)"), 13, R"("WEIGHTS_0":3,"JOINTS_1":2)");
    EXPECT_MESSAGE(error(text), "JOINTS_1 has no WEIGHTS_1");
    text = plainSkin();
    text.replace(text.find(R"("count":2,"type":"MAT4")"), 23, R"("count":8,"type":"VEC4")");
    EXPECT_MESSAGE(error(text), "skin 0 inverseBindMatrices must be MAT4 of float");
    EXPECT_MESSAGE(
        error(skinModel<float, float>(kFloat, {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, kFloat,
                                      {1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0})),
        "JOINTS_0 must be unsigned byte or short");
    EXPECT_MESSAGE(error(skinModel<std::uint8_t, std::uint8_t>(
                       kUnsignedByte, {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, kUnsignedByte,
                       {255, 0, 0, 0, 128, 127, 0, 0, 255, 0, 0, 0})),
                   "WEIGHTS_0 must be float or normalized unsigned byte or short");
    EXPECT_MESSAGE(
        error(skinModel<std::uint8_t, float>(kUnsignedByte, {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0},
                                             kFloat, {1, 0, 0, 0, 1.5f, -0.5f, 0, 0, 1, 0, 0, 0})),
        "a WEIGHTS_0 value is negative or not finite");
}

// ---- Animation samples -----------------------------------------------------------------------

TEST(GltfKeys, StepHoldsEachKeyUntilTheNext) {
    const std::vector<double> times = {0, 1, 2};
    const std::vector<double> values = {0, 10, 20};
    const auto at = [&](double t) {
        return sampleKeys(times, values, 1, Interpolation::Step, t, false)[0];
    };
    EXPECT_EQ(at(0.5), 0.0);
    EXPECT_EQ(at(1.0), 10.0);
    EXPECT_EQ(at(1.999), 10.0);
    EXPECT_EQ(at(2.0), 20.0);
    EXPECT_EQ(at(-1.0), 0.0);  // clamped
    EXPECT_EQ(at(5.0), 20.0);
}

TEST(GltfKeys, LinearBetweenAndAtKeysAndClamped) {
    const std::vector<double> times = {1, 2, 4};
    const std::vector<double> values = {0, 0, 10, 100, 20, 0};  // VEC2
    const auto at = [&](double t) {
        return sampleKeys(times, values, 2, Interpolation::Linear, t, false);
    };
    EXPECT_EQ(at(1.25), (std::vector<double>{2.5, 25}));
    EXPECT_EQ(at(2.0), (std::vector<double>{10, 100}));
    EXPECT_EQ(at(3.0), (std::vector<double>{15, 50}));
    EXPECT_EQ(at(0.0), (std::vector<double>{0, 0}));
    EXPECT_EQ(at(9.0), (std::vector<double>{20, 0}));
}

TEST(GltfKeys, LinearRotationIsSlerpAlongTheShorterArcNormalized) {
    const double s = std::sin(std::acos(-1.0) / 8.0);  // 22.5 degrees
    const double c = std::cos(std::acos(-1.0) / 8.0);
    // From the identity (given at length 2) to 90 degrees about z: halfway is 45 degrees.
    const std::vector<double> times = {0, 1};
    std::vector<double> values = {0, 0, 0, 2, 0, 0, kHalfSqrt2, kHalfSqrt2};
    std::vector<double> q = sampleKeys(times, values, 4, Interpolation::Linear, 0.5, true);
    EXPECT_NEAR(q[0], 0.0, 1e-12);
    EXPECT_NEAR(q[2], s, 1e-12);
    EXPECT_NEAR(q[3], c, 1e-12);
    // A quarter of the way: 22.5 degrees (slerp, not a normalized lerp: that gives 21.0).
    q = sampleKeys(times, values, 4, Interpolation::Linear, 0.25, true);
    EXPECT_NEAR(q[2], std::sin(std::acos(-1.0) / 16.0), 1e-12);
    // The same rotation given as -q: still 45 degrees, not the long way round.
    values = {0, 0, 0, 1, 0, 0, -kHalfSqrt2, -kHalfSqrt2};
    q = sampleKeys(times, values, 4, Interpolation::Linear, 0.5, true);
    EXPECT_NEAR(std::fabs(q[2]), s, 1e-12);
    EXPECT_NEAR(std::fabs(q[3]), c, 1e-12);
    EXPECT_GT(q[2] * q[3], 0.0);  // the same sign: +45 degrees, not -135
}

TEST(GltfKeys, CubicSplineUsesTangentsScaledByTheKeyInterval) {
    // Keys at 0 and 2: (in 0, value 0, out 3), (in 0, value 2, out 0). With s the fraction
    // of the interval d = 2: p = h00·0 + h10·d·3 + h01·2 + h11·d·0.
    const std::vector<double> times = {0, 2};
    const std::vector<double> values = {0, 0, 3, 0, 2, 0};
    const auto at = [&](double t) {
        return sampleKeys(times, values, 1, Interpolation::CubicSpline, t, false)[0];
    };
    EXPECT_DOUBLE_EQ(at(1.0), 1.75);     // s = 1/2: 0.125·6 + 0.5·2
    EXPECT_DOUBLE_EQ(at(0.5), 1.15625);  // s = 1/4: 0.140625·6 + 0.15625·2
    EXPECT_EQ(at(0.0), 0.0);
    EXPECT_EQ(at(2.0), 2.0);
    EXPECT_EQ(at(-3.0), 0.0);  // clamped to the values, not the tangents
    EXPECT_EQ(at(7.0), 2.0);
}

TEST(GltfKeys, CubicSplineRotationsAreNormalized) {
    // Identity to 90 degrees about z with zero tangents: halfway the spline gives the
    // average (0, 0, 0.354, 0.854), normalized to unit length.
    const std::vector<double> values = {0, 0, 0, 0, 0, 0, 0,          1,          0, 0, 0, 0,
                                        0, 0, 0, 0, 0, 0, kHalfSqrt2, kHalfSqrt2, 0, 0, 0, 0};
    const std::vector<double> q =
        sampleKeys({0, 1}, values, 4, Interpolation::CubicSpline, 0.5, true);
    const double length = std::sqrt(0.5 * kHalfSqrt2 * 0.5 * kHalfSqrt2 +
                                    (0.5 + 0.5 * kHalfSqrt2) * (0.5 + 0.5 * kHalfSqrt2));
    EXPECT_NEAR(q[2], 0.5 * kHalfSqrt2 / length, 1e-12);
    EXPECT_NEAR(q[3], (0.5 + 0.5 * kHalfSqrt2) / length, 1e-12);
}

// The triangle (0,0,0), (1,0,0), (0,1,0) at node 0 (translation (0,0,7)), and one animation of
// node 0's `path` by `interpolation` with key `times` and `output` (of `outputCount`
// elements of `outputType`).
std::string animatedModel(const std::string& path, const std::string& interpolation,
                          std::initializer_list<float> times, std::initializer_list<float> output,
                          std::size_t outputCount, const std::string& outputType,
                          const std::string& channelExtra = "") {
    GltfBuilder b;
    b.accessor<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3", 3);
    b.accessor<float>(times, kFloat, "SCALAR", times.size());
    b.accessor<float>(output, kFloat, outputType, outputCount);
    return b.file(R"("scenes":[{"nodes":[0]}],"nodes":[{"mesh":0,"translation":[0,0,7]}],)"
                  R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
                  R"("animations":[{"channels":[{"sampler":0,"target":{"node":0,"path":")" +
                  path + R"("})" + channelExtra +
                  R"(}],"samplers":[{"input":1,"output":2,"interpolation":")" + interpolation +
                  R"("}]}])");
}

GltfOptions at(double time) {
    GltfOptions options;
    options.time = time;
    return options;
}

TEST_F(GltfPose, LinearTranslationBetweenKeysClampedAndOnlyWithATime) {
    const std::string text = animatedModel("translation", "LINEAR", {0, 1, 2},
                                           {0, 0, 0, 10, 0, 0, 10, 20, 0}, 3, "VEC3");
    EXPECT_EQ(load(text, at(0.5)).mesh.triangles[0].vertices[0], vec3(5, 0, 0));
    EXPECT_EQ(load(text, at(1.5)).mesh.triangles[0].vertices[0], vec3(10, 10, 0));
    EXPECT_EQ(load(text, at(1.0)).mesh.triangles[0].vertices[1], vec3(11, 0, 0));
    EXPECT_EQ(load(text, at(-1.0)).mesh.triangles[0].vertices[0], vec3(0, 0, 0));
    EXPECT_EQ(load(text, at(99.0)).mesh.triangles[0].vertices[0], vec3(10, 20, 0));
    // Without a time: the static pose, the node's own translation.
    EXPECT_EQ(load(text).mesh.triangles[0].vertices[0], vec3(0, 0, 7));
}

TEST_F(GltfPose, RotationChannelSlerpsAndKeepsTheNodesTranslation) {
    const float h = static_cast<float>(kHalfSqrt2);
    const std::string text =
        animatedModel("rotation", "LINEAR", {0, 1}, {0, 0, 0, 1, 0, 0, h, h}, 2, "VEC4");
    // 45 degrees about z: (1,0,0) goes to (cos 45, sin 45, 0), then up by the node's z of 7.
    EXPECT_TRUE(near(load(text, at(0.5)).mesh.triangles[0].vertices[1],
                     {static_cast<float>(kHalfSqrt2), static_cast<float>(kHalfSqrt2), 7}));
    EXPECT_TRUE(near(load(text, at(1.0)).mesh.triangles[0].vertices[1], {0, 1, 7}));
}

TEST_F(GltfPose, StepScaleAndCubicSplineTranslation) {
    const std::string step = animatedModel("scale", "STEP", {0, 1}, {1, 1, 1, 2, 2, 2}, 2, "VEC3");
    EXPECT_EQ(load(step, at(0.999)).mesh.triangles[0].vertices[1], vec3(1, 0, 7));
    EXPECT_EQ(load(step, at(1.0)).mesh.triangles[0].vertices[1], vec3(2, 0, 7));
    // x as in GltfKeys.CubicSplineUsesTangentsScaledByTheKeyInterval; in-tangent, value,
    // out-tangent per key.
    const std::string cubic =
        animatedModel("translation", "CUBICSPLINE", {0, 2},
                      {0, 0, 0, 0, 0, 0, 3, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0}, 6, "VEC3");
    EXPECT_EQ(load(cubic, at(1.0)).mesh.triangles[0].vertices[0], vec3(1.75f, 0, 0));
    EXPECT_EQ(load(cubic, at(0.5)).mesh.triangles[0].vertices[0], vec3(1.15625f, 0, 0));
    EXPECT_EQ(load(cubic, at(2.0)).mesh.triangles[0].vertices[0], vec3(2, 0, 0));
}

TEST_F(GltfPose, WeightsChannelDrivesTheMorphTarget) {
    GltfBuilder b;
    const int times = b.accessor<float>({0, 1}, kFloat, "SCALAR", 2);
    const int weights = b.accessor<float>({0, 1}, kFloat, "SCALAR", 2);
    std::string text = morphModel(R"(,"weights":[1])", "", b);
    text.insert(1,
                R"("animations":[{"channels":[{"sampler":0,"target":{"node":0,"path":"weights"}}],)"
                R"("samplers":[{"input":)" +
                    std::to_string(times) + R"(,"output":)" + std::to_string(weights) + "}]}],");
    const Triangle t = load(text, at(0.5)).mesh.triangles[0];
    EXPECT_EQ(t.vertices[0], vec3(0, 0, 1));  // as at weight 0.5
    EXPECT_EQ(t.vertices[1], vec3(2, 0, 0));
    EXPECT_EQ(load(text).mesh.triangles[0].vertices[0], vec3(0, 0, 2));  // the mesh's weight 1
}

TEST_F(GltfPose, AnimatedJointMovesTheSkinBeforeSkinning) {
    // Joint 1 (node 2) turned from none at t = 0 to 90 degrees about z at t = 1.
    const std::string text = plainSkin(
        {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, "", 3, 2,
        R"("animations":[{"channels":[{"sampler":0,"target":{"node":2,"path":"rotation"}}],)"
        R"("samplers":[{"input":5,"output":6}]}],)");
    expectTwoJointPose(load(text, at(1.0)), 1.0f, "at t = 1, as the static pose");
    // At t = 0 joint 1 is unturned: T(0,1,0) T(0,-1,0) = identity, so nothing moves.
    const Triangle t = load(text, at(0.0)).mesh.triangles[0];
    EXPECT_TRUE(near(t.vertices[1], {1, 0, 0}));
    EXPECT_TRUE(near(t.vertices[2], {1, 1, 0}));
    EXPECT_TRUE(near((*t.normals)[2], {1, 0, 0}));
}

TEST_F(GltfPose, BadAnimationsAreOneLineErrors) {
    const std::string good = animatedModel("translation", "LINEAR", {0, 1, 2},
                                           {0, 0, 0, 10, 0, 0, 10, 20, 0}, 3, "VEC3");
    std::string text = good;
    text.replace(text.find(R"("sampler":0)"), 11, R"("sampler":5)");
    EXPECT_MESSAGE(error(text, at(0)),
                   "animation 0 channel 0: names sampler 5, but the animation has 1");
    text = good;
    text.replace(text.find(R"("node":0)"), 8, R"("node":7)");
    EXPECT_MESSAGE(error(text, at(0)), "animation 0 channel 0: targets node 7, but the file has 1");
    EXPECT_MESSAGE(
        error(animatedModel("translation", "LINEAR", {0, 1, 1}, {0, 0, 0, 10, 0, 0, 10, 20, 0}, 3,
                            "VEC3"),
              at(0)),
        "animation 0 sampler 0: the input times are not increasing (key 2 is not after key 1)");
    EXPECT_MESSAGE(
        error(animatedModel("translation", "LINEAR", {0, 1, 2}, {0, 0, 0, 10, 0, 0}, 2, "VEC3"),
              at(0)),
        "animation 0 sampler 0: the output has 2 elements, not 3 (3 keys)");
    EXPECT_MESSAGE(error(animatedModel("translation", "CUBICSPLINE", {0, 1, 2},
                                       {0, 0, 0, 10, 0, 0, 10, 20, 0}, 3, "VEC3"),
                         at(0)),
                   "the output has 3 elements, not 9 (3 keys)");
    EXPECT_MESSAGE(
        error(animatedModel("translation", "SMOOTH", {0, 1}, {0, 0, 0, 1, 0, 0}, 2, "VEC3"), at(0)),
        "unknown interpolation \"SMOOTH\"");
    EXPECT_MESSAGE(error(animatedModel("weights", "LINEAR", {0, 1}, {0, 1}, 2, "SCALAR"), at(0)),
                   "animates the weights of node 0, which has no morph targets");
    EXPECT_MESSAGE(
        error(animatedModel("translation", "LINEAR", {-1, 1}, {0, 0, 0, 1, 0, 0}, 2, "VEC3"),
              at(0)),
        "the first input time is negative");
    text = good;
    text.replace(text.find(R"("translation":[0,0,7])"), 21,
                 R"("matrix":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,7,1])");
    EXPECT_MESSAGE(error(text, at(0)), "animates node 0, which has a matrix");
    GltfOptions second = at(0);
    second.animation = 1;
    EXPECT_MESSAGE(error(good, second), "--animation 1: the file has 1 animation (0 to 0)");
    EXPECT_MESSAGE(error(good, at(std::numeric_limits<double>::infinity())),
                   "the animation time must be a finite number");
    // No time: the animation is not read, so even a broken one leaves the static pose.
    text = good;
    text.replace(text.find(R"("sampler":0)"), 11, R"("sampler":5)");
    EXPECT_EQ(load(text).mesh.triangles[0].vertices[0], vec3(0, 0, 7));
}

// ---- The reader's budget ---------------------------------------------------------------------

TEST(GltfReaderBudget, ReadsPastTheBudgetAreRefusedBeforeTheyAllocate) {
    // One VEC3 accessor of 3 floats: 9 numbers a read; a budget of 20 allows two reads.
    tinygltf::Model model;
    tinygltf::Buffer buffer;
    buffer.data.assign(36, 0);
    model.buffers.push_back(buffer);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteLength = 36;
    model.bufferViews.push_back(view);
    tinygltf::Accessor accessor;
    accessor.bufferView = 0;
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.type = TINYGLTF_TYPE_VEC3;
    accessor.count = 3;
    model.accessors.push_back(accessor);
    // And one of 2^26 VEC4s with no buffer view (zeros): 2^28 numbers, far past the budget.
    accessor.bufferView = -1;
    accessor.type = TINYGLTF_TYPE_VEC4;
    accessor.count = std::size_t{1} << 26;
    model.accessors.push_back(accessor);
    const AccessorReader reader(model, "m.gltf", 20);
    EXPECT_EQ(reader.floats(0, 3, "POSITION").size(), 9u);
    EXPECT_EQ(reader.floats(0, 3, "POSITION").size(), 9u);
    try {
        reader.floats(0, 3, "POSITION");
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "m.gltf: the model reads more than 20 numbers from its accessors (at accessor "
                  "0 (POSITION); an accessor read for many node instances, morph targets or "
                  "channels)");
    }
    const AccessorReader fresh(model, "m.gltf", 20);
    EXPECT_THROW(fresh.floats(1, 4, "WEIGHTS_0"), InputError);  // 2 GiB never allocated
}

// ---- The scene and the camera ----------------------------------------------------------------

// Two scenes: 0 with one triangle (node 0 at x = 5), 1 (the default) with two (nodes 1 and 2);
// cameras met in scene 1 depth first: node 3 (camera 0 at z = 10), its child 4 (camera 1, 20
// further: z = 30), then node 5 (camera 0 at z = 40).
std::string scenesAndCameras() {
    GltfBuilder b;
    b.accessor<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3", 3);
    return b.file(
        R"("scene":1,"scenes":[{"nodes":[0]},{"nodes":[1,3,5,2]}],)"
        R"("nodes":[{"mesh":0,"translation":[5,0,0]},{"mesh":0},{"mesh":0,"translation":[0,0,-1]},)"
        R"({"camera":0,"translation":[0,0,10],"children":[4]},{"camera":1,"translation":[0,0,20]},)"
        R"({"camera":0,"translation":[0,0,40]}],)"
        R"("cameras":[{"type":"perspective","perspective":{"yfov":0.5,"znear":0.1}},)"
        R"({"type":"orthographic","orthographic":{"xmag":1,"ymag":2,"znear":0.1,"zfar":100}}],)"
        R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}])");
}

TEST_F(GltfPose, SceneChoiceAndItsErrors) {
    EXPECT_EQ(load(scenesAndCameras()).mesh.triangles.size(), 2u);  // the default, scene 1
    GltfOptions first;
    first.scene = 0;
    const GltfModel zero = load(scenesAndCameras(), first);
    ASSERT_EQ(zero.mesh.triangles.size(), 1u);
    EXPECT_EQ(zero.mesh.triangles[0].vertices[0], vec3(5, 0, 0));
    EXPECT_FALSE(zero.camera);  // scene 0 has none
    GltfOptions third;
    third.scene = 2;
    EXPECT_MESSAGE(error(scenesAndCameras(), third), "--scene 2: the file has 2 scenes (0 to 1)");
    EXPECT_MESSAGE(error(R"({"asset":{"version":"2.0"}})", first),
                   "--scene 0: the file has no scenes");
}

TEST_F(GltfPose, CameraChoiceInDepthFirstOrderAndItsErrors) {
    const auto cameraAt = [&](std::optional<int> index) {
        GltfOptions options;
        options.camera = index;
        const GltfModel model = load(scenesAndCameras(), options);
        EXPECT_TRUE(model.camera);
        return model.camera.value_or(Camera());
    };
    EXPECT_EQ(cameraAt(std::nullopt).position, vec3(0, 0, 10));
    EXPECT_EQ(cameraAt(0).position, vec3(0, 0, 10));
    EXPECT_EQ(cameraAt(0).projection, Projection::Perspective);
    EXPECT_EQ(cameraAt(1).position, vec3(0, 0, 30));  // the child, below node 3
    EXPECT_EQ(cameraAt(1).projection, Projection::Orthographic);
    EXPECT_EQ(cameraAt(1).orthoHeight, 4.0f);
    EXPECT_EQ(cameraAt(2).position, vec3(0, 0, 40));
    EXPECT_EQ(cameraAt(2).projection, Projection::Perspective);
    GltfOptions fourth;
    fourth.camera = 3;
    EXPECT_MESSAGE(error(scenesAndCameras(), fourth), "--camera 3: scene 1 has 3 cameras (0 to 2)");
    fourth.scene = 0;
    fourth.camera = 0;
    EXPECT_MESSAGE(error(scenesAndCameras(), fourth), "--camera 0: scene 0 has 0 cameras");
}

TEST_F(GltfPose, ChoicesAreOnlyForGltfFiles) {
    const fs::path obj = write("model.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    GltfOptions options;
    options.camera = 0;
    try {
        loadScene(
            obj, [](const std::string&) {}, options);
        ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "--camera 0: only for a .gltf or .glb file rendered on its own, not "
                  "\"model.obj\"");
    }
    options = at(1.0);
    EXPECT_THROW(loadScene(
                     write("scene.json", "{}"), [](const std::string&) {}, options),
                 InputError);
}

}  // namespace
}  // namespace umbra
