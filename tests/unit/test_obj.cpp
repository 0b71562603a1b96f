// OBJ and MTL (README "Meshes"), JSON `mesh` objects (scene-format.md) and rendering an
// .obj on its own (framing.h). Each test writes its tiny files into a folder of its own;
// the expected numbers follow from the file text by hand.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "base/errors.h"
#include "encode_image.h"
#include "scene/framing.h"
#include "scene/mesh.h"
#include "scene/obj.h"
#include "scene/scene.h"
#include "scene/scene_json.h"
#include "support/scene_builders.h"

namespace umbra {
namespace {

namespace fs = std::filesystem;

::testing::AssertionResult same(vec3 actual, vec3 expected) {
    if (actual == expected) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "(" << actual.x << ", " << actual.y << ", " << actual.z << ") != (" << expected.x
           << ", " << expected.y << ", " << expected.z << ")";
}

using test::faceNormal;

// Positions here are exact to 1e-6 unless a test says otherwise.
::testing::AssertionResult near(vec3 actual, vec3 expected, float tolerance = 1e-6f) {
    return test::near(actual, expected, tolerance);
}

std::string modelsDir() {
    return std::string(UMBRA_SOURCE_DIR) + "/scenes/models/";
}

// A folder of the test's own, files written into it, and the warnings a load gave.
class Obj : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        folder = fs::temp_directory_path() / (std::string("umbra-obj-") + info->test_suite_name() +
                                              "-" + info->name() + "-" + std::to_string(getpid()));
        fs::remove_all(folder);
        fs::create_directories(folder);
    }
    void TearDown() override { fs::remove_all(folder); }

    fs::path write(const std::string& name, std::string_view text) const {
        const fs::path file = folder / name;
        fs::create_directories(file.parent_path());
        std::ofstream(file, std::ios::binary) << text;
        return file;
    }

    Warnings collect() {
        return [this](const std::string& message) { warnings.push_back(message); };
    }

    // Writes model.obj (and nothing else) and loads it.
    Mesh load(std::string_view obj) { return loadObj(write("model.obj", obj), collect()); }

    // Loading `obj` as model.obj fails with one line "<folder>/<file>:<line>: <...fragment...>".
    void expectError(std::string_view obj, const std::string& file, int line,
                     std::string_view fragment) {
        SCOPED_TRACE(std::string(obj));
        try {
            load(obj);
            ADD_FAILURE() << "loaded without an error; expected one at " << file << ":" << line;
        } catch (const InputError& error) {
            const std::string message = error.what();
            const std::string start = (folder / file).string() + ":" + std::to_string(line) + ": ";
            EXPECT_TRUE(message.starts_with(start)) << message;
            EXPECT_NE(message.find(fragment), std::string::npos) << message;
            EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        }
    }
    void expectError(std::string_view obj, int line, std::string_view fragment) {
        expectError(obj, "model.obj", line, fragment);
    }

    fs::path folder;
    std::vector<std::string> warnings;
};

constexpr std::string_view kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

// ---- Faces ---------------------------------------------------------------------------------

TEST_F(Obj, OneTriangleWithTheDefaultMaterial) {
    const Mesh mesh = load(std::string(kTriangle) + "f 1 2 3\n");
    ASSERT_EQ(mesh.triangles.size(), 1u);
    const Triangle& t = mesh.triangles[0];
    EXPECT_TRUE(same(t.vertices[0], {0.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(t.vertices[1], {1.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(t.vertices[2], {0.0f, 1.0f, 0.0f}));
    EXPECT_FALSE(t.normals.has_value());
    EXPECT_FALSE(t.texcoords[0].has_value());
    EXPECT_FALSE(t.texcoords[1].has_value());
    EXPECT_FALSE(t.colors.has_value());
    // scene-format.md's material defaults.
    ASSERT_EQ(mesh.materials.size(), 1u);
    EXPECT_EQ(t.material, 0);
    const Material& m = mesh.materials[0];
    EXPECT_EQ(m.name, "default");
    EXPECT_TRUE(same(m.diffuse, vec3(0.8f)));
    EXPECT_TRUE(same(m.ambient, vec3(0.8f)));
    EXPECT_TRUE(same(m.specular, vec3(0.0f)));
    EXPECT_TRUE(same(m.emissive, vec3(0.0f)));
    EXPECT_EQ(m.shininess, 1.0f);
    EXPECT_TRUE(warnings.empty());
}

TEST_F(Obj, EachFaceFormKeepsWhatItNames) {
    const Mesh mesh = load(std::string(kTriangle) +
                           "vt 0.25 0.75\nvt 0.5 0\nvt 1 1\n"
                           "vn 0 0 2\n"  // normalized when read
                           "f 1 2 3\n"
                           "f 1/1 2/2 3/3\n"
                           "f 1//1 2//1 3//1\n"
                           "f 1/1/1 2/2/1 3/3/1\n");
    ASSERT_EQ(mesh.triangles.size(), 4u);
    for (const Triangle& t : mesh.triangles) EXPECT_TRUE(same(t.vertices[1], {1.0f, 0.0f, 0.0f}));

    EXPECT_FALSE(mesh.triangles[0].normals);
    EXPECT_FALSE(mesh.triangles[0].texcoords[0]);

    EXPECT_FALSE(mesh.triangles[1].normals);
    ASSERT_TRUE(mesh.triangles[1].texcoords[0]);
    // shading.md §3a: v becomes 1 - v.
    EXPECT_EQ((*mesh.triangles[1].texcoords[0])[0], glm::vec2(0.25f, 0.25f));
    EXPECT_EQ((*mesh.triangles[1].texcoords[0])[1], glm::vec2(0.5f, 1.0f));
    EXPECT_EQ((*mesh.triangles[1].texcoords[0])[2], glm::vec2(1.0f, 0.0f));

    ASSERT_TRUE(mesh.triangles[2].normals);
    for (const vec3& n : *mesh.triangles[2].normals) EXPECT_TRUE(same(n, {0.0f, 0.0f, 1.0f}));
    EXPECT_FALSE(mesh.triangles[2].texcoords[0]);

    ASSERT_TRUE(mesh.triangles[3].normals);
    ASSERT_TRUE(mesh.triangles[3].texcoords[0]);
    EXPECT_EQ((*mesh.triangles[3].texcoords[0])[2], glm::vec2(1.0f, 0.0f));
}

TEST_F(Obj, TexcoordWithOnlyUHasVZero) {
    const Mesh mesh = load(std::string(kTriangle) + "vt 0.5\nf 1/1 2/1 3/1\n");
    ASSERT_TRUE(mesh.triangles[0].texcoords[0]);
    EXPECT_EQ((*mesh.triangles[0].texcoords[0])[0], glm::vec2(0.5f, 1.0f));
}

TEST_F(Obj, NegativeIndicesCountBackFromTheLastVertexSoFar) {
    const Mesh mesh = load(std::string(kTriangle) +
                           "f -3 -2 -1\n"
                           "v 0 0 1\n"
                           "vn 1 0 0\n"
                           "f -1 -3//-1 -2//-1\n");
    ASSERT_EQ(mesh.triangles.size(), 2u);
    EXPECT_TRUE(same(mesh.triangles[0].vertices[0], {0.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(mesh.triangles[0].vertices[2], {0.0f, 1.0f, 0.0f}));
    // Four vertices now: -1 is (0, 0, 1), -3 is (1, 0, 0), -2 is (0, 1, 0).
    EXPECT_TRUE(same(mesh.triangles[1].vertices[0], {0.0f, 0.0f, 1.0f}));
    EXPECT_TRUE(same(mesh.triangles[1].vertices[1], {1.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(mesh.triangles[1].vertices[2], {0.0f, 1.0f, 0.0f}));
    // One corner without a normal: the face normal for the whole face.
    EXPECT_FALSE(mesh.triangles[1].normals);
}

TEST_F(Obj, QuadIsFanTriangulatedIntoTwoTriangles) {
    const Mesh mesh = load("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    ASSERT_EQ(mesh.triangles.size(), 2u);
    const vec3 a(0.0f, 0.0f, 0.0f), b(1.0f, 0.0f, 0.0f), c(1.0f, 1.0f, 0.0f), d(0.0f, 1.0f, 0.0f);
    // (a, b, c) and (a, c, d), both counter-clockwise like the quad.
    EXPECT_TRUE(same(mesh.triangles[0].vertices[0], a));
    EXPECT_TRUE(same(mesh.triangles[0].vertices[1], b));
    EXPECT_TRUE(same(mesh.triangles[0].vertices[2], c));
    EXPECT_TRUE(same(mesh.triangles[1].vertices[0], a));
    EXPECT_TRUE(same(mesh.triangles[1].vertices[1], c));
    EXPECT_TRUE(same(mesh.triangles[1].vertices[2], d));
    for (const Triangle& t : mesh.triangles) EXPECT_TRUE(same(faceNormal(t), {0.0f, 0.0f, 1.0f}));
}

TEST_F(Obj, PolygonOfNCornersGivesNMinusTwoTriangles) {
    const Mesh mesh = load(
        "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\nv -1 0.5 0\n"
        "f 1 2 3 4 5 6\n");
    ASSERT_EQ(mesh.triangles.size(), 4u);
    EXPECT_TRUE(same(mesh.triangles[3].vertices[0], {0.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(mesh.triangles[3].vertices[1], {-1.0f, 1.0f, 0.0f}));
    EXPECT_TRUE(same(mesh.triangles[3].vertices[2], {-1.0f, 0.5f, 0.0f}));
}

// README "Limits": a face of 10^6 corners is refused at its 65537th, before its fan of
// triangles is built.
TEST_F(Obj, FacesOfMoreThan65536CornersAreRefused) {
    const auto face = [](int corners) {
        // 1 2 3 2 3 ...: a fan of triangles alternately facing either way.
        std::string text = std::string(kTriangle) + "f 1";
        for (int i = 1; i < corners; ++i) text += i % 2 == 1 ? " 2" : " 3";
        return text + "\n";
    };
    EXPECT_EQ(load(face(65536)).triangles.size(), 65534u);
    expectError(face(1'000'000), 4, "a face has more than 65536 vertices, umbra's limit");
}

TEST_F(Obj, CrlfTabsCommentsAndBlankLinesAreFine) {
    const Mesh mesh = load(
        "# a comment\r\n\r\n  v\t0 0 0 \r\nv 1 0 0 # trailing comment\r\n"
        "\tv 0 1 0\r\n   \r\no thing\r\ng group one\r\ns off\r\ns 1\r\n"
        "f 1 2 3 \r\nf 1 2 3");  // the last line without a line ending
    EXPECT_EQ(mesh.triangles.size(), 2u);
    EXPECT_TRUE(same(mesh.triangles[1].vertices[2], {0.0f, 1.0f, 0.0f}));
    EXPECT_TRUE(warnings.empty());
}

TEST_F(Obj, VertexNormalsOnlyWhereEveryCornerHasOne) {
    const Mesh mesh = load(std::string(kTriangle) +
                           "vn 0 0 1\nvn 0 0.6 0.8\nvn 0 0 0\n"
                           "f 1//1 2//2 3//1\n"  // all three: used, in corner order
                           "f 1//1 2//1 3\n"     // one missing: the face normal
                           "f 1//1 2//1 3//3\n"  // a zero normal is unusable: the face normal
                           "f 1//1 2//2 3//1 1//2\n");  // a quad: both triangles keep theirs
    ASSERT_EQ(mesh.triangles.size(), 5u);
    ASSERT_TRUE(mesh.triangles[0].normals);
    EXPECT_TRUE(near((*mesh.triangles[0].normals)[1], {0.0f, 0.6f, 0.8f}));
    EXPECT_FALSE(mesh.triangles[1].normals);
    EXPECT_FALSE(mesh.triangles[2].normals);
    ASSERT_TRUE(mesh.triangles[3].normals);
    ASSERT_TRUE(mesh.triangles[4].normals);
    // (c0, c2, c3) of the quad: normals 1, 1, 2.
    EXPECT_TRUE(same((*mesh.triangles[4].normals)[1], {0.0f, 0.0f, 1.0f}));
    EXPECT_TRUE(near((*mesh.triangles[4].normals)[2], {0.0f, 0.6f, 0.8f}));
}

TEST_F(Obj, VertexWithWOrColourIsAccepted) {
    const Mesh mesh = load("v 0 0 0 1\nv 1 0 0 0.5 0.5 0.5\nv 0 1 0\nf 1 2 3\n");
    ASSERT_EQ(mesh.triangles.size(), 1u);
    EXPECT_TRUE(same(mesh.triangles[0].vertices[1], {1.0f, 0.0f, 0.0f}));
}

TEST_F(Obj, EmptyFileHasNoTriangles) {
    EXPECT_TRUE(load("").triangles.empty());
    EXPECT_TRUE(load("# only a comment\n\n").triangles.empty());
    EXPECT_TRUE(load("v 1 2 3\n").triangles.empty());
    EXPECT_TRUE(load("").materials.empty());
    EXPECT_TRUE(warnings.empty());
}

TEST_F(Obj, UnknownStatementsAreIgnoredWithOneWarningPerKind) {
    const Mesh mesh =
        load(std::string(kTriangle) + "curv 0 1 1 2\nl 1 2\nl 2 3\nvp 0.5\nf 1 2 3\n");
    EXPECT_EQ(mesh.triangles.size(), 1u);
    ASSERT_EQ(warnings.size(), 3u);
    EXPECT_EQ(warnings[0], (folder / "model.obj").string() + ":4: ignoring \"curv\" statements");
    EXPECT_NE(warnings[1].find(":5: ignoring \"l\" statements"), std::string::npos) << warnings[1];
    EXPECT_NE(warnings[2].find("\"vp\""), std::string::npos) << warnings[2];
}

TEST_F(Obj, ManyUnknownKindsStopWarningAfterTen) {
    std::string obj;
    for (int i = 0; i < 30; ++i) obj += "unknown" + std::to_string(i) + " 1\n";
    load(obj);
    EXPECT_EQ(warnings.size(), 11u);  // ten kinds and one "and any further"
    EXPECT_NE(warnings.back().find("further"), std::string::npos) << warnings.back();
}

// ---- Materials -----------------------------------------------------------------------------

constexpr std::string_view kMtl =
    "# two materials\n"
    "newmtl red\n"
    "  Ka 0.125 0.25 0.5\n"
    "  Kd 1 0 0\n"
    "  Ks 0.5 0.5 0.5\n"
    "  Ns 50\n"
    "  Ke 0 0 2\n"
    "  Ni 1.5\n  d 1\n  Tr 0\n  Tf 1 1 1\n  illum 2\n"
    "newmtl grey\n"
    "  Kd 0.5\n";  // one number: r = g = b; no Ka: ambient = diffuse

TEST_F(Obj, MtlValuesMapToTheMaterial) {
    write("model.mtl", kMtl);
    const Mesh mesh = load(std::string("mtllib model.mtl\n") + std::string(kTriangle) +
                           "f 1 2 3\n"  // before any usemtl: the default material
                           "usemtl grey\nf 1 2 3\nusemtl red\nf 1 2 3\nusemtl grey\nf 1 2 3\n");
    ASSERT_EQ(mesh.triangles.size(), 4u);
    // In order of first use: default, grey, red.
    ASSERT_EQ(mesh.materials.size(), 3u);
    EXPECT_EQ(mesh.triangles[0].material, 0);
    EXPECT_EQ(mesh.triangles[1].material, 1);
    EXPECT_EQ(mesh.triangles[2].material, 2);
    EXPECT_EQ(mesh.triangles[3].material, 1);
    EXPECT_EQ(mesh.materials[0].name, "default");

    const Material& grey = mesh.materials[1];
    EXPECT_EQ(grey.name, "grey");
    EXPECT_TRUE(same(grey.diffuse, vec3(0.5f)));
    EXPECT_TRUE(same(grey.ambient, vec3(0.5f)));
    EXPECT_TRUE(same(grey.specular, vec3(0.0f)));
    EXPECT_EQ(grey.shininess, 1.0f);

    const Material& red = mesh.materials[2];
    EXPECT_EQ(red.name, "red");
    EXPECT_TRUE(same(red.ambient, {0.125f, 0.25f, 0.5f}));
    EXPECT_TRUE(same(red.diffuse, {1.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(red.specular, vec3(0.5f)));
    EXPECT_TRUE(same(red.emissive, {0.0f, 0.0f, 2.0f}));
    EXPECT_EQ(red.shininess, 50.0f);
    EXPECT_EQ(red.model, ShadingModel::Phong);
    // shading.md §8: Ni is the ior; d 1 and Tr 0 are opaque; illum 2 neither reflects nor
    // transmits, so Tf is not used.
    EXPECT_EQ(red.ior, 1.5f);
    EXPECT_EQ(red.alphaMode, AlphaMode::Opaque);
    EXPECT_EQ(red.alpha, 1.0f);
    EXPECT_FALSE(red.reflective.has_value());
    EXPECT_TRUE(same(red.transmissive, vec3(0.0f)));
    EXPECT_FALSE(red.fresnel);
    EXPECT_TRUE(red.doubleSided);  // shading.md §2a: MTL materials are double-sided
    EXPECT_TRUE(warnings.empty());
}

TEST_F(Obj, MtllibIsRelativeToTheObjFolderAndMayListSeveralFiles) {
    write("sub/a.mtl", "newmtl a\nKd 1 0 0\n");
    write("sub/b.mtl", "newmtl b\nKd 0 1 0\n");
    const fs::path obj =
        write("sub/model.obj", std::string("mtllib a.mtl b.mtl\n") + std::string(kTriangle) +
                                   "usemtl b\nf 1 2 3\nusemtl a\nf 1 2 3\n");
    const Mesh mesh = loadObj(obj, collect());
    ASSERT_EQ(mesh.materials.size(), 2u);
    EXPECT_TRUE(same(mesh.materials[0].diffuse, {0.0f, 1.0f, 0.0f}));
    EXPECT_TRUE(same(mesh.materials[1].diffuse, {1.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(warnings.empty());
}

TEST_F(Obj, UsemtlMayComeBeforeItsMtllib) {
    write("late.mtl", "newmtl late\nKd 0 0 1\n");
    const Mesh mesh = load(std::string(kTriangle) + "usemtl late\nf 1 2 3\nmtllib late.mtl\n");
    ASSERT_EQ(mesh.materials.size(), 1u);
    EXPECT_TRUE(same(mesh.materials[0].diffuse, {0.0f, 0.0f, 1.0f}));
}

TEST_F(Obj, MissingMtlGivesTheDefaultMaterialAndOneWarning) {
    const Mesh mesh = load(std::string("mtllib nowhere.mtl\n") + std::string(kTriangle) +
                           "usemtl red\nf 1 2 3\nusemtl blue\nf 1 2 3\n");
    ASSERT_EQ(mesh.triangles.size(), 2u);
    ASSERT_EQ(mesh.materials.size(), 1u);
    EXPECT_EQ(mesh.materials[0].name, "default");
    EXPECT_EQ(mesh.triangles[0].material, 0);
    EXPECT_EQ(mesh.triangles[1].material, 0);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_TRUE(warnings[0].starts_with((folder / "model.obj").string() + ":1: ")) << warnings[0];
    EXPECT_NE(warnings[0].find("nowhere.mtl: cannot read"), std::string::npos) << warnings[0];
    EXPECT_NE(warnings[0].find("default material"), std::string::npos) << warnings[0];
}

TEST_F(Obj, UnknownMaterialNameGivesTheDefaultMaterialAndOneWarning) {
    write("model.mtl", kMtl);
    const Mesh mesh = load(std::string("mtllib model.mtl\n") + std::string(kTriangle) +
                           "usemtl green\nf 1 2 3\nusemtl red\nf 1 2 3\nusemtl green\nf 1 2 3\n");
    ASSERT_EQ(mesh.materials.size(), 2u);  // default (for green), red
    EXPECT_EQ(mesh.materials[mesh.triangles[0].material].name, "default");
    EXPECT_EQ(mesh.materials[mesh.triangles[1].material].name, "red");
    EXPECT_EQ(mesh.triangles[2].material, mesh.triangles[0].material);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find(":5: material \"green\" is not defined"), std::string::npos)
        << warnings[0];
}

TEST_F(Obj, MissingTextureFilesAreOneWarningEachAndKeepTheColour) {
    write("model.mtl", "newmtl a\nKd 1 0 0\nmap_Kd a.png\nmap_Ke e.png\nnewmtl b\nmap_Kd b.png\n");
    const Mesh mesh =
        load(std::string("mtllib model.mtl\n") + std::string(kTriangle) + "usemtl a\nf 1 2 3\n");
    ASSERT_EQ(warnings.size(), 2u);  // a.png and e.png; b is not used
    EXPECT_TRUE(warnings[0].starts_with((folder / "a.png").string() + ": cannot read: "))
        << warnings[0];
    EXPECT_NE(warnings[1].find("e.png"), std::string::npos) << warnings[1];
    EXPECT_TRUE(same(mesh.materials[0].diffuse, vec3(1.0f, 0.0f, 0.0f)));
    EXPECT_EQ(mesh.materials[0].diffuseTexture.texture, -1);
    EXPECT_EQ(mesh.materials[0].emissiveTexture.texture, -1);
    EXPECT_TRUE(mesh.textures.empty());
}

TEST_F(Obj, MapKdAndMapKeAreDecodedOnceEachRelativeToTheMtlFile) {
    const std::vector<std::uint8_t> rgba = {10, 20, 30, 255, 40, 50, 60, 255};
    write("maps/wood grain.png", test::encodePng(2, 1, 4, rgba));
    write("maps/lib.mtl",
          "newmtl a\nKd 0.5 0.5 0.5\nmap_Kd -s 1 1 1 -clamp on wood grain.png\n"
          "newmtl b\nmap_Kd wood grain.png\nmap_Ke wood grain.png\n");
    const Mesh mesh = load(std::string("mtllib maps/lib.mtl\n") + std::string(kTriangle) +
                           "vt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 1 2 3\n");
    ASSERT_EQ(mesh.images.size(), 1u);
    EXPECT_EQ(mesh.images[0].rgba, rgba);
    EXPECT_EQ(mesh.images[0].name, (folder / "maps" / "wood grain.png").string());
    ASSERT_EQ(mesh.textures.size(), 2u);  // clamped for a, repeating for b
    const Material& a = mesh.materials[0];
    const Material& b = mesh.materials[1];
    EXPECT_EQ(mesh.textures[a.diffuseTexture.texture].wrapS, Wrap::Clamp);
    EXPECT_EQ(mesh.textures[a.diffuseTexture.texture].wrapT, Wrap::Clamp);
    EXPECT_EQ(a.emissiveTexture.texture, -1);
    EXPECT_EQ(mesh.textures[b.diffuseTexture.texture].wrapS, Wrap::Repeat);
    EXPECT_EQ(b.emissiveTexture.texture, b.diffuseTexture.texture);
    EXPECT_TRUE(same(a.diffuse, vec3(0.5f)));  // Kd multiplies the texture
    ASSERT_EQ(warnings.size(), 1u);            // -s is ignored
    EXPECT_NE(warnings[0].find("ignoring texture map options other than -clamp"), std::string::npos)
        << warnings[0];
}

TEST_F(Obj, EachMapKeepsItsOwnClampOption) {
    write("a.png", test::encodePng(1, 1, 4, {1, 2, 3, 4}));
    write("model.mtl", "newmtl a\nmap_Kd -clamp on a.png\nmap_Ke a.png\n");
    const Mesh mesh =
        load(std::string("mtllib model.mtl\n") + std::string(kTriangle) + "usemtl a\nf 1 2 3\n");
    const Material& m = mesh.materials[0];
    EXPECT_EQ(mesh.images.size(), 1u);
    ASSERT_EQ(mesh.textures.size(), 2u);
    EXPECT_EQ(mesh.textures[m.diffuseTexture.texture].wrapS, Wrap::Clamp);
    EXPECT_EQ(mesh.textures[m.emissiveTexture.texture].wrapS, Wrap::Repeat);
}

TEST_F(Obj, TextureThatDoesNotDecodeIsAnErrorNamingIt) {
    write("bad.png", "\x89PNG\r\n\x1a\n and then nothing");
    write("model.mtl", "newmtl a\nmap_Kd bad.png\n");
    try {
        load(std::string("mtllib model.mtl\n") + std::string(kTriangle) + "usemtl a\nf 1 2 3\n");
        ADD_FAILURE() << "loaded";
    } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_TRUE(
            message.starts_with((folder / "bad.png").string() + ": cannot decode the texture"))
            << message;
    }
}

TEST_F(Obj, MapOptionsAreChecked) {
    const std::pair<std::string, std::string> cases[] = {
        {"map_Kd -clamp maybe x.png", "-clamp must be on or off"},
        {"map_Kd -zoom 2 x.png", "unknown option \"-zoom\""},
        {"map_Kd -clamp on", "needs a file name"},
    };
    for (const auto& [statement, fragment] : cases) {
        write("a.mtl", "newmtl a\n" + statement + "\n");
        expectError(std::string("mtllib a.mtl\n") + std::string(kTriangle) + "usemtl a\nf 1 2 3\n",
                    "a.mtl", 2, fragment);
    }
}

TEST_F(Obj, OtherTextureMapsAreIgnoredWithOneWarningPerFile) {
    write("model.mtl", "newmtl a\nmap_Ks s.png\nbump n.png\nmap_d d.png\n");
    const Mesh mesh =
        load(std::string("mtllib model.mtl\n") + std::string(kTriangle) + "usemtl a\nf 1 2 3\n");
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_TRUE(warnings[0].starts_with((folder / "model.mtl").string() + ":2: ")) << warnings[0];
    EXPECT_NE(warnings[0].find("map_Kd and map_Ke only"), std::string::npos) << warnings[0];
}

TEST_F(Obj, RepeatedNewmtlKeepsTheFirstWithAWarning) {
    const std::vector<MtlMaterial> materials =
        parseMtl("newmtl a\nKd 1 0 0\nnewmtl a\nKd 0 1 0\n", "x.mtl", collect());
    ASSERT_EQ(materials.size(), 1u);
    EXPECT_TRUE(same(materials[0].material.diffuse, {1.0f, 0.0f, 0.0f}));
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_TRUE(warnings[0].starts_with("x.mtl:3: ")) << warnings[0];
}

// ---- MTL coverage, refraction and illum (shading.md §8) ------------------------------------

// The one material of an .mtl file of one newmtl followed by `statements`.
Material mtlMaterial(const std::string& statements) {
    const std::vector<MtlMaterial> materials =
        parseMtl("newmtl m\n" + statements, "x.mtl", [](const std::string&) {});
    EXPECT_EQ(materials.size(), 1u);
    return materials.empty() ? Material{} : materials[0].material;
}

TEST_F(Obj, DissolveBelowOneBlendsWithAlphaD) {
    const Material quarter = mtlMaterial("d 0.25\n");
    EXPECT_EQ(quarter.alphaMode, AlphaMode::Blend);
    EXPECT_EQ(quarter.alpha, 0.25f);
    // Tr = 1 - d.
    const Material tr = mtlMaterial("Tr 0.25\n");
    EXPECT_EQ(tr.alphaMode, AlphaMode::Blend);
    EXPECT_EQ(tr.alpha, 0.75f);
    const Material none = mtlMaterial("d 0\n");
    EXPECT_EQ(none.alphaMode, AlphaMode::Blend);
    EXPECT_EQ(none.alpha, 0.0f);
    for (const char* opaque : {"d 1\n", "Tr 0\n", "", "d 0.5\nd 1\n", "d 0.5\nTr 0\n"}) {
        const Material m = mtlMaterial(opaque);
        EXPECT_EQ(m.alphaMode, AlphaMode::Opaque) << opaque;
        EXPECT_EQ(m.alpha, 1.0f) << opaque;
    }
    // The last of d and Tr written is the one used.
    EXPECT_EQ(mtlMaterial("d 1\nTr 0.5\n").alpha, 0.5f);
}

TEST_F(Obj, NiIsTheIor) {
    EXPECT_EQ(mtlMaterial("Ni 1.33\n").ior, 1.33f);
    EXPECT_EQ(mtlMaterial("Ni 0.5\n").ior, 0.5f);
    EXPECT_EQ(mtlMaterial("Kd 1 1 1\n").ior, 1.5f);  // scene-format.md's default
}

// Ks (0.5, 0.25, 0.125) and Tf (0.25, 0.5, 0.75) under each illum value.
TEST_F(Obj, IllumDecidesReflectionTransmissionAndFresnel) {
    const vec3 ks(0.5f, 0.25f, 0.125f);
    const vec3 tf(0.25f, 0.5f, 0.75f);
    for (int illum = 0; illum <= 10; ++illum) {
        SCOPED_TRACE("illum " + std::to_string(illum));
        const Material m = mtlMaterial("Ks 0.5 0.25 0.125\nTf 0.25 0.5 0.75\nillum " +
                                       std::to_string(illum) + "\n");
        const bool reflects = illum >= 3 && illum <= 7;
        const bool transmits = illum == 4 || illum == 6 || illum == 7;
        ASSERT_EQ(m.reflective.has_value(), reflects);
        if (reflects) {
            EXPECT_TRUE(same(*m.reflective, ks));
        }
        EXPECT_TRUE(same(m.transmissive, transmits ? tf : vec3(0.0f)));
        EXPECT_EQ(m.fresnel, illum == 5 || illum == 7);
        EXPECT_EQ(m.f90, 1.0f);
        EXPECT_TRUE(same(m.specular, ks));  // Ks stays the Phong specular colour too
        EXPECT_EQ(m.alphaMode, AlphaMode::Opaque);
    }
}

TEST_F(Obj, IllumUsesKsAndTfWrittenAfterIt) {
    const Material m = mtlMaterial("illum 7\nKs 0.25 0.25 0.25\nTf 0.5 0.5 0.5\n");
    ASSERT_TRUE(m.reflective.has_value());
    EXPECT_TRUE(same(*m.reflective, vec3(0.25f)));
    EXPECT_TRUE(same(m.transmissive, vec3(0.5f)));
    EXPECT_TRUE(m.fresnel);
}

TEST_F(Obj, TransmittingIllumWithoutTfTransmitsWhite) {
    const Material m = mtlMaterial("Ks 0.125 0.125 0.125\nillum 6\n");
    EXPECT_TRUE(same(m.transmissive, vec3(1.0f)));
    EXPECT_TRUE(same(*m.reflective, vec3(0.125f)));
}

// shading.md §7: "given" counts even for black, so under Fresnel F0 is 0, not from Ni.
TEST_F(Obj, ReflectingIllumWithoutKsReflectsTheDefaultBlack) {
    const Material m = mtlMaterial("Ni 1.5\nillum 5\n");
    ASSERT_TRUE(m.reflective.has_value());
    EXPECT_TRUE(same(*m.reflective, vec3(0.0f)));
    EXPECT_TRUE(m.fresnel);
}

TEST_F(Obj, TfAndNiWithoutIllumStayOpaque) {
    const Material m = mtlMaterial("Ks 0.04\nNi 1.6\nTf 0.95 0.95 0.95\n");
    EXPECT_EQ(m.ior, 1.6f);
    EXPECT_FALSE(m.reflective.has_value());
    EXPECT_TRUE(same(m.transmissive, vec3(0.0f)));
    EXPECT_FALSE(m.fresnel);
}

// Real files have Ks + Tf above 1 (and Ks above 1): MTL values are taken as given, neither
// refused nor clamped nor scaled (scene-format.md's sum rule is for JSON scenes).
TEST_F(Obj, MtlReflectionAndTransmissionAreTakenAsGiven) {
    const Material m = mtlMaterial("Ks 0.9 1.5 0.9\nTf 0.9 0.25 1\nillum 4\n");
    EXPECT_TRUE(same(*m.reflective, {0.9f, 1.5f, 0.9f}));
    EXPECT_TRUE(same(m.transmissive, {0.9f, 0.25f, 1.0f}));
}

// Each material starts afresh: the illum and Tf of one (or of a repeated newmtl, which is
// still checked) do not reach the next.
TEST_F(Obj, IllumAndTfBelongToTheirOwnMaterial) {
    const std::vector<MtlMaterial> materials = parseMtl(
        "newmtl a\nKs 1\nTf 0.5\nillum 7\nnewmtl a\nillum 4\nnewmtl b\nKs 1\n"
        "newmtl c\nillum 4\n",
        "x.mtl", collect());
    ASSERT_EQ(materials.size(), 3u);
    EXPECT_TRUE(same(materials[0].material.transmissive, vec3(0.5f)));
    EXPECT_FALSE(materials[1].material.reflective.has_value());
    EXPECT_TRUE(same(materials[1].material.transmissive, vec3(0.0f)));
    EXPECT_TRUE(same(materials[2].material.transmissive, vec3(1.0f)));  // Tf's default
    EXPECT_FALSE(materials[2].material.fresnel);
    EXPECT_EQ(warnings.size(), 1u);  // the repeated "a"
}

TEST_F(Obj, BadCoverageRefractionAndIllumAreErrors) {
    const std::pair<std::string, std::string> cases[] = {
        {"d 1.5", "d must be in [0, 1]"},
        {"d -0.25", "d must be in [0, 1]"},
        {"Tr 2", "Tr must be in [0, 1]"},
        {"d opaque", "\"opaque\" is not a number"},
        {"d", "d needs 1 number"},
        {"Tr 0.5 0.5", "Tr has more than 1 number"},
        {"Ni 0", "Ni must be > 0"},
        {"Ni -1.33", "Ni must be > 0"},
        {"Ni 1e39", "out of float range"},
        {"Ni", "Ni needs 1 number"},
        {"Tf 1.5 1 1", "Tf must not exceed 1"},
        {"Tf 2", "Tf must not exceed 1"},
        {"Tf 0 -0.5 0", "Tf must not be negative"},
        {"Tf 1 1", "Tf needs 3 numbers (r g b), not 2"},
        {"Tf spectral glass.rfl", "Tf spectral colours are not supported"},
        {"illum 2.5", "illum must be an integer"},
        {"illum two", "\"two\" is not a number"},
        {"illum", "illum needs 1 number"},
    };
    const std::string obj =
        std::string("mtllib model.mtl\n") + std::string(kTriangle) + "usemtl a\nf 1 2 3\n";
    for (const auto& [statement, fragment] : cases) {
        write("model.mtl", "newmtl a\n" + statement + "\n");
        expectError(obj, "model.mtl", 2, fragment);
    }
    for (const char* keyword : {"d 1", "Tr 0", "Ni 1.5", "Tf 1 1 1", "illum 2"}) {
        write("model.mtl", std::string(keyword) + "\nnewmtl a\n");
        expectError(obj, "model.mtl", 1, "comes before any newmtl");
    }
}

TEST_F(Obj, BadMtlValueMessageIsOneExactLine) {
    write("model.mtl", "newmtl glass\nKd 1 1 1\nd 1.25\n");
    try {
        load(std::string("mtllib model.mtl\n") + std::string(kTriangle) + "f 1 2 3\n");
        ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()),
                  (folder / "model.mtl").string() + ":3: d must be in [0, 1]");
    }
    write("model.mtl", "newmtl glass\nNi 0.0\n");
    try {
        load(std::string("mtllib model.mtl\n") + std::string(kTriangle) + "f 1 2 3\n");
        ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()),
                  (folder / "model.mtl").string() + ":2: Ni must be > 0");
    }
}

// ---- Bad files: one line naming the file and line ------------------------------------------

TEST_F(Obj, IndexZeroIsAnError) {
    expectError(std::string(kTriangle) + "f 0 1 2\n", 4, "face index 0 is invalid");
    expectError(std::string(kTriangle) + "vt 0 0\nf 1/0 2/1 3/1\n", 5,
                "texture coordinate index 0 is invalid");
    expectError(std::string(kTriangle) + "vn 0 0 1\nf 1//1 2//0 3//1\n", 5, "normal index 0");
}

TEST_F(Obj, IndexOutOfRangeIsAnError) {
    try {
        load(std::string(kTriangle) + "\nf 1 2 9\n");
        ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()), (folder / "model.obj").string() +
                                                 ":5: face index 9 is out of range (3 vertices)");
    }
    expectError(std::string(kTriangle) + "f 1 2 4\n", 4, "face index 4 is out of range");
    // Only what is defined so far counts.
    expectError(std::string(kTriangle) + "f 1 2 4\nv 1 1 1\n", 4, "face index 4 is out of range");
    expectError(std::string(kTriangle) + "vt 0 0\nf 1/1 2/2 3/1\n", 5,
                "texture coordinate index 2 is out of range (1 texture coordinate)");
    expectError(std::string(kTriangle) + "f 1//1 2//1 3//1\n", 4,
                "normal index 1 is out of range (0 normals)");
    expectError(std::string(kTriangle) + "f 1 2 99999999999999999999999\n", 4, "out of range");
}

TEST_F(Obj, NegativeIndexOutOfRangeIsAnError) {
    expectError(std::string(kTriangle) + "f -1 -2 -4\n", 4,
                "face index -4 is out of range (3 vertices)");
    expectError(std::string(kTriangle) + "vn 0 0 1\nf 1//-2 2//-1 3//-1\n", 5,
                "normal index -2 is out of range (1 normal)");
    expectError(std::string(kTriangle) + "f 1 2 -9223372036854775808\n", 4, "out of range");
}

TEST_F(Obj, FaceOfFewerThanThreeVerticesIsAnError) {
    expectError(std::string(kTriangle) + "f 1 2\n", 4, "a face needs at least 3 vertices");
    expectError(std::string(kTriangle) + "f\n", 4, "this one has 0");
}

TEST_F(Obj, MalformedFaceVertexIsAnError) {
    for (const char* corner :
         {"1/", "1/1/", "/1", "1/1/1/1", "1//", "x", "1x", "+1", "1.5", "--1"}) {
        expectError(std::string(kTriangle) + "vt 0 0\nvn 0 0 1\nf 1 2 " + corner + "\n", 6,
                    "is not a face vertex");
    }
}

TEST_F(Obj, BadNumberIsAnError) {
    expectError("v 1 2 x\n", 1, "\"x\" is not a number");
    expectError("v 1 2 3\nv 1 2 3.0.0\n", 2, "\"3.0.0\" is not a number");
    expectError("v 1 2 nan\n", 1, "is not a number");
    expectError("v 1 2 +-3\n", 1, "is not a number");
    expectError("v 1 2 1e39\n", 1, "out of float range");
    expectError("v 1 2 inf\n", 1, "out of float range");
    expectError("vn 1 0 1e999\n", 1, "out of float range");
    expectError("v 1 2\n", 1, "v needs 3 numbers (x y z), not 2");
    expectError("v 1 2 3 4 5\n", 1, "v needs 3 numbers");
    expectError("v 1 2 3 4 5 6 7\n", 1, "v has more than 6 numbers");
    expectError("vn 1 0\n", 1, "vn needs 3 numbers");
    expectError("vt\n", 1, "vt needs 1 to 3 numbers");
    // Too small for float (or even double) is 0, not an error.
    EXPECT_EQ(load("v 1e-50 1e-400 -1E-999\nv 0 0 0\nv 1 1 1\nf 1 2 3\n").triangles[0].vertices[0],
              vec3(0.0f));
    // A '+' sign is allowed, as C's strtod allows it.
    EXPECT_EQ(load("v +1 -2 3e0\nv 0 0 0\nv 1 1 1\nf 1 2 3\n").triangles[0].vertices[0],
              vec3(1.0f, -2.0f, 3.0f));
}

TEST_F(Obj, GarbageBytesAreAnError) {
    expectError(std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), 1, "not an OBJ/MTL statement");
    expectError(std::string(kTriangle) + std::string("f 1 2 3\0\n", 9), 4, "is not a face vertex");
    expectError(std::string(kTriangle) + "{\"json\": true}\n", 4, "not an OBJ/MTL statement");
    expectError("1 2 3\n", 1, "not an OBJ/MTL statement: \"1\"");
}

TEST_F(Obj, MessagesStayOneLineAndShort) {
    const std::string long_token(1000, 'x');
    try {
        load("v 1 2 " + long_token + "\x01\n");
        ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_LT(message.size(), (folder / "model.obj").string().size() + 100) << message;
        for (const char c : message) EXPECT_GE(static_cast<unsigned char>(c), 0x20);
    }
}

TEST_F(Obj, BadMtlIsAnErrorNamingTheMtlFile) {
    const std::string obj = std::string("mtllib model.mtl\n") + std::string(kTriangle);
    write("model.mtl", "Kd 1 0 0\n");
    expectError(obj, "model.mtl", 1, "Kd comes before any newmtl");
    write("model.mtl", "newmtl a\nKd 1 -1 0\n");
    expectError(obj, "model.mtl", 2, "Kd must not be negative");
    write("model.mtl", "newmtl a\n\nKs 1 1\n");
    expectError(obj, "model.mtl", 3, "Ks needs 3 numbers (r g b), not 2");
    write("model.mtl", "newmtl a\nKd spectral file.rfl\n");
    expectError(obj, "model.mtl", 2, "spectral colours are not supported");
    write("model.mtl", "newmtl a\nNs -2\n");
    expectError(obj, "model.mtl", 2, "Ns must not be negative");
    write("model.mtl", "newmtl a\nNs high\n");
    expectError(obj, "model.mtl", 2, "\"high\" is not a number");
    write("model.mtl", "newmtl\n");
    expectError(obj, "model.mtl", 1, "newmtl needs a name");
    expectError("usemtl\n", 1, "usemtl needs a name");
    expectError("mtllib   \n", 1, "mtllib needs a file name");
}

TEST_F(Obj, UnreadableFileIsAnError) {
    const fs::path missing = folder / "missing.obj";
    try {
        loadObj(missing, collect());
        ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()),
                  missing.string() + ": cannot read: No such file or directory");
    }
    fs::create_directories(folder / "dir.obj");
    try {
        loadObj(folder / "dir.obj", collect());
        ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find("dir.obj: cannot read: is a directory"),
                  std::string::npos);
    }
}

// Not a fuzzer, but its promise: mutated files are loaded or refused, never a crash.
TEST_F(Obj, MutatedFilesAreLoadedOrRefused) {
    const std::string seed =
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 1\n"
        "vn 0 0 1\nusemtl a\nf 1/1/1 2/2/1 3/1/1 4/2/1\nf -1 -2 -3\n";
    write("m.mtl", "newmtl a\nKd 1 0.5 0\nKs 1 1 1\nNs 20\n");
    const std::string alphabet = "0123456789 -+./\n\r#efvntslxmu\0\xff";
    std::uint32_t state = 12345;
    const auto random = [&state](std::uint32_t n) {
        state = state * 1664525u + 1013904223u;
        return (state >> 8) % n;
    };
    int loaded = 0;
    for (int round = 0; round < 3000; ++round) {
        std::string text = seed;
        for (std::uint32_t edits = 1 + random(4); edits > 0; --edits) {
            const std::size_t at = random(static_cast<std::uint32_t>(text.size()));
            const char c = alphabet[random(static_cast<std::uint32_t>(alphabet.size()))];
            switch (random(3)) {
                case 0:
                    text[at] = c;
                    break;
                case 1:
                    text.insert(at, 1, c);
                    break;
                default:
                    text.erase(at, 1);
                    break;
            }
        }
        try {
            parseObj(text, "fuzz.obj", folder, [](const std::string&) {});
            ++loaded;
        } catch (const InputError& error) {
            const std::string message = error.what();
            EXPECT_TRUE(message.starts_with("fuzz.obj:") ||
                        message.find(".mtl") != std::string::npos)
                << message;
            EXPECT_EQ(message.find('\n'), std::string::npos);
        }
    }
    EXPECT_GT(loaded, 0);
}

// ---- The shipped models --------------------------------------------------------------------

TEST_F(Obj, CornellBoxHas36TrianglesAndItsEightMaterials) {
    // 18 faces in the file, all quads (one with a trailing space): 36 triangles.
    const Mesh mesh = loadObj(modelsDir() + "CornellBox/CornellBox-Original.obj", collect());
    EXPECT_EQ(mesh.triangles.size(), 36u);
    ASSERT_EQ(mesh.materials.size(), 8u);
    EXPECT_EQ(mesh.materials[0].name, "floor");
    EXPECT_EQ(mesh.materials[7].name, "light");
    EXPECT_TRUE(same(mesh.materials[7].emissive, {17.0f, 12.0f, 4.0f}));
    EXPECT_TRUE(same(mesh.materials[4].diffuse, {0.63f, 0.065f, 0.05f}));  // leftWall
    EXPECT_EQ(mesh.materials[4].name, "leftWall");
    EXPECT_EQ(mesh.materials[4].shininess, 10.0f);
    EXPECT_EQ(mesh.materials[4].ior, 1.5f);  // Ni 1.5 with illum 2: opaque, no reflection
    EXPECT_FALSE(mesh.materials[4].reflective.has_value());
    EXPECT_EQ(mesh.materials[0].ior, 1.0f);  // floor: Ni 1.0
    // The floor's first vertex is -1.01 0.00 0.99.
    EXPECT_TRUE(same(mesh.triangles[0].vertices[0], {-1.01f, 0.0f, 0.99f}));
    EXPECT_TRUE(warnings.empty()) << warnings[0];
}

// The material called `name` of a mesh (its materials are in order of first use).
const Material& materialNamed(const Mesh& mesh, std::string_view name) {
    for (const Material& m : mesh.materials) {
        if (m.name == name) return m;
    }
    ADD_FAILURE() << "no material " << name;
    static const Material none;
    return none;
}

// A material that neither reflects nor transmits and is opaque (shading.md §8: illum 2 or
// none, d 1).
void expectPlain(const Material& m) {
    SCOPED_TRACE(m.name);
    EXPECT_FALSE(m.reflective.has_value());
    EXPECT_TRUE(same(m.transmissive, vec3(0.0f)));
    EXPECT_FALSE(m.fresnel);
    EXPECT_EQ(m.alphaMode, AlphaMode::Opaque);
    EXPECT_EQ(m.alpha, 1.0f);
}

// The one warning of the Cornell variants: the light's "Pe" (not MTL, and not umbra's).
void expectOnlyThePeWarning(const std::vector<std::string>& warnings) {
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("ignoring \"Pe\" statements"), std::string::npos) << warnings[0];
}

TEST_F(Obj, CornellBoxWaterHasARefractingWaterSurfaceAndTwoMirrorSpheres) {
    const Mesh mesh = loadObj(modelsDir() + "CornellBox/CornellBox-Water.obj", collect());
    EXPECT_EQ(mesh.triangles.size(), 7088u);
    ASSERT_EQ(mesh.materials.size(), 9u);
    // water: Ks 0.30, Tf 0.10, Ni 1.33, illum 7.
    const Material& water = materialNamed(mesh, "water");
    EXPECT_EQ(water.ior, 1.33f);
    EXPECT_TRUE(same(water.transmissive, vec3(0.1f)));
    ASSERT_TRUE(water.reflective.has_value());
    EXPECT_TRUE(same(*water.reflective, vec3(0.3f)));
    EXPECT_TRUE(water.fresnel);
    EXPECT_EQ(water.f90, 1.0f);
    EXPECT_EQ(water.alphaMode, AlphaMode::Opaque);
    EXPECT_FALSE(water.thin);
    // leftSphere: Ks 0.95, illum 5 (a Fresnel mirror, F0 = Ks).
    const Material& left = materialNamed(mesh, "leftSphere");
    ASSERT_TRUE(left.reflective.has_value());
    EXPECT_TRUE(same(*left.reflective, vec3(0.95f)));
    EXPECT_TRUE(left.fresnel);
    EXPECT_TRUE(same(left.transmissive, vec3(0.0f)));
    // rightSphere: Ks 0.30, Tf 0.10, Ni 2.5, illum 7.
    const Material& right = materialNamed(mesh, "rightSphere");
    EXPECT_EQ(right.ior, 2.5f);
    EXPECT_TRUE(same(right.transmissive, vec3(0.1f)));
    EXPECT_TRUE(same(*right.reflective, vec3(0.3f)));
    // The light's "d 1", "Tr 0" and "Tf 1 1 1" with illum 2: opaque, nothing transmitted.
    const Material& light = materialNamed(mesh, "light");
    expectPlain(light);
    EXPECT_TRUE(same(light.emissive, vec3(1.0f)));
    for (const char* wall : {"floor", "ceiling", "backWall", "rightWall", "leftWall"}) {
        expectPlain(materialNamed(mesh, wall));
    }
    expectOnlyThePeWarning(warnings);
}

TEST_F(Obj, CornellBoxMirrorHasAMirrorTallBox) {
    const Mesh mesh = loadObj(modelsDir() + "CornellBox/CornellBox-Mirror.obj", collect());
    EXPECT_EQ(mesh.triangles.size(), 36u);
    ASSERT_EQ(mesh.materials.size(), 8u);
    // tallBox: Ks 0.95, Ni 3.3, illum 5 ("newmtl tallBox " with a trailing space).
    const Material& mirror = materialNamed(mesh, "tallBox");
    ASSERT_TRUE(mirror.reflective.has_value());
    EXPECT_TRUE(same(*mirror.reflective, vec3(0.95f)));
    EXPECT_TRUE(mirror.fresnel);
    EXPECT_EQ(mirror.ior, 3.3f);
    EXPECT_TRUE(same(mirror.transmissive, vec3(0.0f)));
    EXPECT_TRUE(same(mirror.diffuse, vec3(0.01f)));
    for (const char* other :
         {"floor", "ceiling", "backWall", "rightWall", "leftWall", "shortBox", "light"}) {
        expectPlain(materialNamed(mesh, other));
    }
    expectOnlyThePeWarning(warnings);
}

// Both give Ni or Tf without an illum: the spheres stay opaque Phong surfaces.
TEST_F(Obj, CornellBoxSphereAndGlossyReadNiButNeitherReflectNorTransmit) {
    const Mesh sphere = loadObj(modelsDir() + "CornellBox/CornellBox-Sphere.obj", collect());
    EXPECT_EQ(sphere.triangles.size(), 2188u);
    ASSERT_EQ(sphere.materials.size(), 8u);
    // rightSphere: Ks 0.04, Ns 200, Ni 1.6, Tf 0.95, no illum.
    const Material& glass = materialNamed(sphere, "rightSphere");
    EXPECT_EQ(glass.ior, 1.6f);
    EXPECT_TRUE(same(glass.specular, vec3(0.04f)));
    EXPECT_EQ(glass.shininess, 200.0f);
    for (const Material& m : sphere.materials) expectPlain(m);
    expectOnlyThePeWarning(warnings);

    warnings.clear();
    const Mesh glossy = loadObj(modelsDir() + "CornellBox/CornellBox-Glossy.obj", collect());
    EXPECT_EQ(glossy.triangles.size(), 1112u);
    ASSERT_EQ(glossy.materials.size(), 8u);
    // sphere: Ks 0.7, Ns 32, Tf 0.3, no Ni and no illum.
    const Material& ball = materialNamed(glossy, "sphere");
    EXPECT_EQ(ball.ior, 1.5f);
    EXPECT_TRUE(same(ball.specular, vec3(0.7f)));
    EXPECT_EQ(ball.shininess, 32.0f);
    for (const Material& m : glossy.materials) expectPlain(m);
    expectOnlyThePeWarning(warnings);
}

TEST_F(Obj, SpotQuadsGiveAsManyTrianglesAsItsTriangulation) {
    // 2928 quads, 5856 triangles; vt but no vn.
    const Mesh quads = loadObj(modelsDir() + "keenan-spot/spot_quadrangulated.obj", collect());
    const Mesh triangles = loadObj(modelsDir() + "keenan-spot/spot_triangulated.obj", collect());
    EXPECT_EQ(quads.triangles.size(), 5856u);
    EXPECT_EQ(triangles.triangles.size(), 5856u);
    EXPECT_FALSE(triangles.triangles[0].normals);
    EXPECT_TRUE(triangles.triangles[0].texcoords[0]);
    const Mesh low = loadObj(modelsDir() + "odedstein-spot/spot_low_resolution.obj", collect());
    EXPECT_EQ(low.triangles.size(), 1654u);
    EXPECT_TRUE(low.triangles[0].normals);
    const Mesh cube = loadObj(modelsDir() + "odedstein-cube/cube.obj", collect());
    EXPECT_EQ(cube.triangles.size(), 48u);
    EXPECT_TRUE(warnings.empty());
}

// ---- JSON mesh objects ---------------------------------------------------------------------

// (1,0,0), (0,1,0), (0,0,0): counter-clockwise seen from +z, vertex normals +z.
constexpr std::string_view kNormalTriangle =
    "v 1 0 0\nv 0 1 0\nv 0 0 0\nvn 0 0 1\n"
    "f 1//1 2//1 3//1\n";

class MeshObject : public Obj {
protected:
    // A scene with material "red" and one mesh object of tri.obj; `fields` are added to it.
    Scene scene(std::string_view fields) {
        write("tri.obj", kNormalTriangle);
        const std::string text =
            R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0]},
                "materials": {"red": {"diffuse": [1, 0, 0]}},
                "objects": [{"type": "mesh", "file": "tri.obj")" +
            std::string(fields.empty() ? "" : ", ") + std::string(fields) + "}]}";
        return parseSceneJson(text, "test.json", folder, collect());
    }

    void expectSceneError(std::string_view fields, std::string_view path,
                          std::string_view fragment) {
        SCOPED_TRACE(std::string(fields));
        try {
            scene(fields);
            ADD_FAILURE() << "no error; expected one at " << path;
        } catch (const InputError& error) {
            const std::string message = error.what();
            EXPECT_TRUE(message.starts_with("test.json: " + std::string(path) + ": ")) << message;
            EXPECT_NE(message.find(fragment), std::string::npos) << message;
            EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        }
    }
};

TEST_F(MeshObject, WithoutTransformKeepsTheFileAndItsMaterials) {
    const Scene s = scene("");
    ASSERT_EQ(s.triangles.size(), 1u);
    EXPECT_TRUE(same(s.triangles[0].vertices[0], {1.0f, 0.0f, 0.0f}));
    // The file's default material follows the scene's "red".
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[0].name, "red");
    EXPECT_EQ(s.triangles[0].material, 1);
    EXPECT_EQ(s.materials[1].name, "default");
}

TEST_F(MeshObject, ScaleThenRotateThenTranslate) {
    // p -> 2p -> about y by 90: (x, y, z) -> (z, y, -x) -> + (1, 2, 3).
    const Scene s =
        scene(R"("transform": {"translate": [1, 2, 3], "rotate": [0, 90, 0], "scale": 2})");
    ASSERT_EQ(s.triangles.size(), 1u);
    const Triangle& t = s.triangles[0];
    EXPECT_TRUE(same(t.vertices[0], {1.0f, 2.0f, 1.0f}));  // (1,0,0) -> (2,0,0) -> (0,0,-2)
    EXPECT_TRUE(same(t.vertices[1], {1.0f, 4.0f, 3.0f}));  // (0,1,0) -> (0,2,0)
    EXPECT_TRUE(same(t.vertices[2], {1.0f, 2.0f, 3.0f}));  // the origin
    ASSERT_TRUE(t.normals);
    for (const vec3& n : *t.normals) EXPECT_TRUE(same(n, {1.0f, 0.0f, 0.0f}));  // +z turned
    EXPECT_TRUE(same(faceNormal(t), {1.0f, 0.0f, 0.0f}));
}

TEST_F(MeshObject, RotatesAboutXThenYThenZ) {
    // x by 90: (x, y, z) -> (x, -z, y); then y by 90: -> (z, y, -x).
    // (0,1,0) -> (0,0,1) -> (1,0,0); rotating y first would give (0,0,1).
    const Scene s = scene(R"("transform": {"rotate": [90, 90, 0]})");
    const Triangle& t = s.triangles[0];
    EXPECT_TRUE(same(t.vertices[0], {0.0f, 0.0f, -1.0f}));
    EXPECT_TRUE(same(t.vertices[1], {1.0f, 0.0f, 0.0f}));
    // The normal +z: -> (0,-1,0) -> (0,-1,0).
    EXPECT_TRUE(same((*t.normals)[0], {0.0f, -1.0f, 0.0f}));
    // z by 90 last: (x, y, z) -> (-y, x, z).
    const Scene z = scene(R"("transform": {"rotate": [0, 0, 90]})");
    EXPECT_TRUE(same(z.triangles[0].vertices[0], {0.0f, 1.0f, 0.0f}));
}

TEST_F(MeshObject, ArbitraryAnglesRotateToo) {
    // About z by 30: (1,0,0) -> (cos 30, sin 30, 0).
    const Scene s = scene(R"("transform": {"rotate": [0, 0, 30]})");
    EXPECT_TRUE(near(s.triangles[0].vertices[0], {std::sqrt(3.0f) / 2.0f, 0.5f, 0.0f}));
    EXPECT_TRUE(near((*s.triangles[0].normals)[0], {0.0f, 0.0f, 1.0f}));
}

TEST_F(MeshObject, NormalsUseTheInverseTranspose) {
    // A normal (0, 1, 1)/sqrt 2 under scale (1, 2, 1) becomes (0, 1/2, 1) normalized,
    // (0, 1, 2)/sqrt 5; transforming it like a position would give (0, 2, 1)/sqrt 5.
    write("slope.obj", "v 0 0 0\nv 0 -1 1\nv 1 0 0\nvn 0 1 1\nf 1//1 2//1 3//1\n");
    const std::string text =
        R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0]},
            "objects": [{"type": "mesh", "file": "slope.obj",
                         "transform": {"scale": [1, 2, 1]}}]})";
    const Scene s = parseSceneJson(text, "test.json", folder, collect());
    const float r5 = std::sqrt(5.0f);
    EXPECT_TRUE(near((*s.triangles[0].normals)[0], {0.0f, 1.0f / r5, 2.0f / r5}));
    // It stays perpendicular to the scaled surface.
    EXPECT_TRUE(near(faceNormal(s.triangles[0]), {0.0f, 1.0f / r5, 2.0f / r5}));
}

TEST_F(MeshObject, NegativeScaleKeepsTheFrontCounterClockwise) {
    // Mirrored in x: (1,0,0) -> (-1,0,0). Without the swap of two corners the face normal
    // would be -z while the vertex normals stay +z.
    const Scene s = scene(R"("transform": {"scale": [-1, 1, 1]})");
    const Triangle& t = s.triangles[0];
    EXPECT_TRUE(same(t.vertices[0], {-1.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(t.vertices[1], {0.0f, 0.0f, 0.0f}));
    EXPECT_TRUE(same(t.vertices[2], {0.0f, 1.0f, 0.0f}));
    EXPECT_TRUE(same(faceNormal(t), {0.0f, 0.0f, 1.0f}));
    for (const vec3& n : *t.normals) EXPECT_TRUE(same(n, {0.0f, 0.0f, 1.0f}));
    // Two negative components are a rotation: no swap.
    const Scene twice = scene(R"("transform": {"scale": [-1, -1, 1]})");
    EXPECT_TRUE(same(twice.triangles[0].vertices[1], {0.0f, -1.0f, 0.0f}));
    EXPECT_TRUE(same(faceNormal(twice.triangles[0]), {0.0f, 0.0f, 1.0f}));
}

TEST_F(MeshObject, MaterialOverridesEveryMaterialOfTheFile) {
    write("two.mtl", "newmtl a\nKd 0 1 0\nnewmtl b\nKd 0 0 1\n");
    write("two.obj",
          "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
          "usemtl a\nf 1 2 3\nusemtl b\nf 1 2 3\n");
    const std::string text = R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0]},
        "materials": {"red": {"diffuse": [1, 0, 0]}},
        "objects": [{"type": "mesh", "file": "two.obj", "material": "red"},
                    {"type": "mesh", "file": "two.obj"}]})";
    const Scene s = parseSceneJson(text, "test.json", folder, collect());
    ASSERT_EQ(s.triangles.size(), 4u);
    ASSERT_EQ(s.materials.size(), 3u);  // red, then the second object's a and b
    EXPECT_EQ(s.triangles[0].material, 0);
    EXPECT_EQ(s.triangles[1].material, 0);
    EXPECT_EQ(s.triangles[2].material, 1);
    EXPECT_EQ(s.triangles[3].material, 2);
    EXPECT_TRUE(same(s.materials[2].diffuse, {0.0f, 0.0f, 1.0f}));
}

TEST_F(MeshObject, BadFieldsAreErrorsNamingThePath) {
    expectSceneError(R"("transform": {"shear": 1})", "objects[0].transform.shear", "unknown key");
    expectSceneError(R"("transform": {"scale": 0})", "objects[0].transform.scale", "must not be 0");
    expectSceneError(R"("transform": {"scale": [1, 0, 1]})", "objects[0].transform.scale[1]",
                     "must not be 0");
    expectSceneError(R"("transform": {"scale": "big"})", "objects[0].transform.scale",
                     "must be a number or an array of 3 numbers");
    expectSceneError(R"("transform": {"rotate": [0, 90]})", "objects[0].transform.rotate",
                     "must be an array of 3 numbers");
    expectSceneError(R"("transform": [1, 2, 3])", "objects[0].transform", "must be an object");
    expectSceneError(R"("material": "blue")", "objects[0].material", "unknown material");
    expectSceneError(R"("radius": 1)", "objects[0].radius", "not a field of a mesh");
    expectSceneError(R"("transform": {"scale": 1e38, "translate": [3e38, 0, 0]})",
                     "objects[0].transform", "out of float range");
}

TEST_F(MeshObject, FileErrorsNameTheJsonPath) {
    const auto sceneWithFile = [&](const std::string& file) {
        return R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0]},
                   "objects": [{"type": "mesh", "file": )" +
               file + "}]}";
    };
    const auto expectFileError = [&](const std::string& file, std::string_view fragment) {
        SCOPED_TRACE(file);
        try {
            parseSceneJson(sceneWithFile(file), "test.json", folder, collect());
            ADD_FAILURE() << "no error";
        } catch (const InputError& error) {
            const std::string message = error.what();
            EXPECT_TRUE(message.starts_with("test.json: objects[0].file: ")) << message;
            EXPECT_NE(message.find(fragment), std::string::npos) << message;
            EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        }
    };
    expectFileError(R"("nowhere.obj")",
                    (folder / "nowhere.obj").string() + ": cannot read: No such file");
    expectFileError(R"("models/Suzanne.gltf")",
                    "Suzanne.gltf: cannot read: No such file or directory");
    expectFileError(R"("scan.GLB")", "scan.GLB: cannot read: No such file or directory");
    expectFileError(R"("part.stl")", "must be a .gltf, .glb or .obj file");
    expectFileError("7", "must be a string");
    write("bad.obj", "v 0 0 0\nf 1 2 3\n");
    expectFileError(R"("bad.obj")", (folder / "bad.obj").string() + ":2: face index 2 is out");
    try {
        parseSceneJson(R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0]},
                           "objects": [{"type": "mesh"}]})",
                       "test.json", folder, collect());
        ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()), "test.json: objects[0].file: missing required field");
    }
}

TEST_F(MeshObject, CornellBoxSceneLoads) {
    const Scene s =
        loadScene(std::string(UMBRA_SOURCE_DIR) + "/scenes/cornell-box.json", collect());
    EXPECT_EQ(s.triangles.size(), 36u);
    EXPECT_EQ(s.materials.size(), 8u);
    EXPECT_TRUE(warnings.empty());
}

// ---- An .obj on its own: framing.h -----------------------------------------------------------

TEST_F(Obj, LoadSceneFramesAnObjOnItsOwn) {
    // Two triangles spanning the box (0,0,0)..(2,2,2): centre (1,1,1), radius sqrt 3.
    const fs::path file = write("box.obj", "v 0 0 0\nv 2 0 0\nv 2 2 2\nv 0 2 2\nf 1 2 3 4\n");
    const Scene s = loadScene(file, collect());
    ASSERT_EQ(s.triangles.size(), 2u);
    EXPECT_TRUE(same(s.camera.target, {1.0f, 1.0f, 1.0f}));
    EXPECT_EQ(s.camera.projection, Projection::Perspective);
    EXPECT_EQ(s.camera.fov, 45.0f);
    EXPECT_EQ(s.camera.width, 640);
    EXPECT_EQ(s.camera.height, 480);
    // The bounding sphere just fits the height: distance = sqrt 3 / sin 22.5 degrees.
    const vec3 view = s.camera.position - s.camera.target;
    EXPECT_NEAR(glm::length(view), std::sqrt(3.0f) / std::sin(glm::radians(22.5f)), 1e-5f);
    EXPECT_TRUE(near(glm::normalize(view), glm::normalize(vec3(0.4f, 0.35f, 1.0f))));
    // Every vertex is in the view cone.
    for (const Triangle& t : s.triangles) {
        for (const vec3& v : t.vertices) {
            const float cosine =
                glm::dot(glm::normalize(v - s.camera.position), glm::normalize(-view));
            EXPECT_GE(cosine, std::cos(glm::radians(22.5f)) - 1e-6f);
        }
    }
    // The light rig, and the image settings.
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].type, LightType::Point);
    EXPECT_TRUE(near(s.lights[0].position - s.camera.target,
                     3.0f * std::sqrt(3.0f) * glm::normalize(vec3(0.6f, 1.2f, 1.0f)), 1e-5f));
    EXPECT_GT(s.lights[0].position.y, 2.0f);  // above the model
    EXPECT_EQ(s.lights[1].type, LightType::Directional);
    EXPECT_GT(s.lights[1].direction.x, 0.0f);  // from the left
    EXPECT_TRUE(same(s.ambient, vec3(0.1f)));
    EXPECT_TRUE(same(s.background, vec3(0.05f)));
    EXPECT_EQ(s.samples, 4);
    EXPECT_EQ(s.encoding, Encoding::Srgb);
    ASSERT_EQ(s.materials.size(), 1u);
}

TEST_F(Obj, LoadSceneOfAnObjWithoutFacesIsAnError) {
    const fs::path file = write("points.obj", "v 0 0 0\n");
    try {
        loadScene(file, collect());
        ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()), file.string() + ": has no faces to render");
    }
}

TEST_F(Obj, FlatOrTinyModelsStillGetACamera) {
    // A single degenerate triangle at one point: a radius of its own, a usable camera.
    const Scene s = loadScene(write("dot.obj", "v 5 5 5\nf 1 1 1\n"), collect());
    EXPECT_TRUE(same(s.camera.target, vec3(5.0f)));
    EXPECT_GT(glm::length(s.camera.position - s.camera.target), 0.0f);
}

// glTF itself: test_gltf.cpp. An invalid one is one error naming the file.
TEST_F(Obj, InvalidGltfIsAnErrorNamingTheFile) {
    const fs::path file = write("model.gltf", "{}");
    try {
        loadScene(file, collect());
        ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
        EXPECT_TRUE(std::string(error.what()).starts_with(file.string() + ": ")) << error.what();
    }
}

}  // namespace
}  // namespace umbra
