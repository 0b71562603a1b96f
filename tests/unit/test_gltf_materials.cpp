// glTF materials, textures, extensions and lights as shading.md §8 and §3a read them (README
// "glTF"): tiny files written by each test, whose expected values follow from the file text by
// hand; and 16-bit PNG textures, reduced to 8 bits before anything else.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "encode_image.h"
#include "scene/gltf.h"
#include "scene/gltf_materials.h"
#include "scene/image_decode.h"
#include "scene/scene.h"
#include "support/scene_builders.h"

namespace umbra {
namespace {

namespace fs = std::filesystem;

using test::near;

constexpr float kPi = 3.14159265358979f;

// ---- PNG files of any bit depth, written by hand (stb_image_write has no 16-bit PNG) ----------

std::uint32_t crc32(const std::string& bytes) {
    std::uint32_t crc = 0xffffffffu;
    for (unsigned char byte : bytes) {
        crc ^= byte;
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

std::string bigEndian32(std::uint32_t v) {
    return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
            static_cast<char>(v)};
}

std::string chunk(const std::string& type, const std::string& data) {
    return bigEndian32(static_cast<std::uint32_t>(data.size())) + type + data +
           bigEndian32(crc32(type + data));
}

// A PNG of `rows` (each row's samples, big-endian as PNG stores them, without filter bytes),
// zlib-wrapped in stored deflate blocks, with `extra` chunks before the data.
std::string pngFile(int width, int height, int bitDepth, int colourType,
                    const std::vector<std::string>& rows, const std::string& extra = "") {
    std::string raw;
    for (const std::string& row : rows) raw += '\0' + row;  // filter: none
    std::string zlib = "\x78\x01";
    for (std::size_t at = 0; at == 0 || at < raw.size(); at += 65535) {
        const std::size_t n = std::min<std::size_t>(65535, raw.size() - at);
        zlib += static_cast<char>(at + n == raw.size() ? 1 : 0);
        zlib += static_cast<char>(n & 0xff);
        zlib += static_cast<char>(n >> 8);
        zlib += static_cast<char>(~n & 0xff);
        zlib += static_cast<char>((~n >> 8) & 0xff);
        zlib += raw.substr(at, n);
    }
    std::uint32_t a = 1, b = 0;
    for (unsigned char byte : raw) {
        a = (a + byte) % 65521;
        b = (b + a) % 65521;
    }
    zlib += bigEndian32((b << 16) | a);
    const std::string header = bigEndian32(static_cast<std::uint32_t>(width)) +
                               bigEndian32(static_cast<std::uint32_t>(height)) +
                               static_cast<char>(bitDepth) + static_cast<char>(colourType) +
                               std::string(3, '\0');
    return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", header) + extra +
           chunk("IDAT", zlib) + chunk("IEND", "");
}

std::string samples16(std::initializer_list<std::uint16_t> values) {
    std::string out;
    for (std::uint16_t v : values) {
        out += static_cast<char>(v >> 8);
        out += static_cast<char>(v & 0xff);
    }
    return out;
}

// README, shading.md §3a: a 16-bit channel is reduced to 8 bits, rounding.
std::uint8_t reduced(std::uint16_t c) {
    return static_cast<std::uint8_t>((c * 255u + 32767u) / 65535u);
}

TEST(DecodeImage16, GreyIsReducedTo8BitsNotEncodedAsIfLinear) {
    // 16448 = 0.251 of 65535: 64 once reduced (the 8-bit code that is sRGB-decoded later), not
    // 136, libpng's sRGB encoding of 0.251, which its simplified API gave when it took 16-bit
    // data for linear light.
    const std::vector<std::uint16_t> values = {0, 16448, 32768, 65535, 1000, 40000, 128, 65406};
    std::string row;
    for (std::uint16_t v : values) row += samples16({v});
    const TextureImage image =
        decodeImage(pngFile(static_cast<int>(values.size()), 1, 16, 0, {row}), "grey16.png");
    ASSERT_EQ(image.width, 8);
    ASSERT_EQ(image.rgba.size(), 32u);
    EXPECT_EQ(image.rgba[4], 64);
    for (std::size_t i = 0; i < values.size(); ++i) {
        EXPECT_EQ(image.rgba[4 * i], reduced(values[i])) << values[i];
        EXPECT_EQ(image.rgba[4 * i + 1], reduced(values[i])) << values[i];
        EXPECT_EQ(image.rgba[4 * i + 2], reduced(values[i])) << values[i];
        EXPECT_EQ(image.rgba[4 * i + 3], 255);
    }
    EXPECT_EQ(reduced(128), 0);      // 0.498 rounds down
    EXPECT_EQ(reduced(129), 1);      // 0.502 rounds up
    EXPECT_EQ(reduced(65406), 254);  // 254.498: down
    EXPECT_EQ(reduced(65407), 255);  // 254.502: up
}

TEST(DecodeImage16, RgbRgbaAndGreyAlphaAreReducedChannelByChannel) {
    const TextureImage rgb = decodeImage(
        pngFile(2, 1, 16, 2, {samples16({1000, 32768, 65535, 40000, 16448, 0})}), "rgb16.png");
    EXPECT_EQ(rgb.rgba, (std::vector<std::uint8_t>{reduced(1000), 128, 255, 255, reduced(40000), 64,
                                                   0, 255}));
    const TextureImage rgba =
        decodeImage(pngFile(1, 1, 16, 6, {samples16({40000, 32768, 65535, 16384})}), "rgba16.png");
    // Alpha is not premultiplied into the colour, and reduced like it.
    EXPECT_EQ(rgba.rgba, (std::vector<std::uint8_t>{reduced(40000), 128, 255, 64}));
    const TextureImage greyAlpha =
        decodeImage(pngFile(1, 1, 16, 4, {samples16({16448, 32768})}), "ga16.png");
    EXPECT_EQ(greyAlpha.rgba, (std::vector<std::uint8_t>{64, 64, 64, 128}));
}

TEST(DecodeImage16, PngGammaChunksAreIgnored) {
    // glTF 2.0: colour-space chunks must be ignored; a gAMA of 1.0 (100000) would otherwise make
    // libpng re-encode 64 as 136 (checked with its simplified API).
    const std::string gamma = chunk("gAMA", bigEndian32(100000));
    const TextureImage eight =
        decodeImage(pngFile(1, 1, 8, 2, {std::string("\x40\x80\xff", 3)}, gamma), "gamma8.png");
    EXPECT_EQ(eight.rgba, (std::vector<std::uint8_t>{64, 128, 255, 255}));
    const TextureImage sixteen =
        decodeImage(pngFile(1, 1, 16, 0, {samples16({16448})}, gamma), "gamma16.png");
    EXPECT_EQ(sixteen.rgba, (std::vector<std::uint8_t>{64, 64, 64, 255}));
}

TEST(DecodeImage16, PaletteWithTransparencyAndLowBitGreyExpand) {
    // Palette: 0 = (10, 20, 30), 1 = (200, 100, 50) with tRNS alpha 7 for entry 0.
    const std::string palette = chunk("PLTE", std::string("\x0a\x14\x1e\xc8\x64\x32", 6)) +
                                chunk("tRNS", std::string("\x07", 1));
    const TextureImage indexed =
        decodeImage(pngFile(2, 1, 8, 3, {std::string("\x00\x01", 2)}, palette), "palette.png");
    EXPECT_EQ(indexed.rgba, (std::vector<std::uint8_t>{10, 20, 30, 7, 200, 100, 50, 255}));
    // 2-bit grey: 0, 1, 2, 3 become 0, 85, 170, 255.
    const TextureImage grey2 =
        decodeImage(pngFile(4, 1, 2, 0, {std::string("\x1b", 1)}), "grey2.png");
    EXPECT_EQ(grey2.rgba, (std::vector<std::uint8_t>{0, 0, 0, 255, 85, 85, 85, 255, 170, 170, 170,
                                                     255, 255, 255, 255, 255}));
}

// ---- Materials -------------------------------------------------------------------------------

// The unit triangle with TEXCOORD_0 = TEXCOORD_1 = its xy, primitive `primitiveMaterial`
// (`,"material":0` or nothing), the `materials` array text, and three textures of one 2x1
// image tex.png: 0 with sampler 0 (magFilter NEAREST, a mipmapping minFilter), 1 with sampler 1
// (LINEAR), 2 with none. `extra` is added to the root object.
std::string model(const std::string& materials, const std::string& extra = "",
                  const std::string& primitiveMaterial = R"(,"material":0)") {
    return R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1,"TEXCOORD_1":1})" +
           primitiveMaterial +
           R"(}]}],"buffers":[{"byteLength":60,"uri":"tri.bin"}],)"
           R"("bufferViews":[{"buffer":0,"byteLength":60}],)"
           R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},)"
           R"({"bufferView":0,"byteOffset":36,"componentType":5126,"count":3,"type":"VEC2"}],)"
           R"("textures":[{"source":0,"sampler":0},{"source":0,"sampler":1},{"source":0}],)"
           R"("samplers":[{"magFilter":9728,"minFilter":9987},{"magFilter":9729,"minFilter":9728}],)"
           R"("images":[{"uri":"tex.png"}],"materials":)" +
           materials + extra + "}";
}

class GltfMaterials : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        folder = fs::temp_directory_path() / (std::string("umbra-gltf-materials-") + info->name() +
                                              "-" + std::to_string(getpid()));
        fs::remove_all(folder);
        fs::create_directories(folder);
        std::string bytes;
        const float values[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1};
        bytes.append(reinterpret_cast<const char*>(values), sizeof values);
        write("tri.bin", bytes);
        write("tex.png", test::encodePng(2, 1, 4, {10, 20, 30, 255, 40, 50, 60, 128}));
    }
    void TearDown() override { fs::remove_all(folder); }

    fs::path write(const std::string& name, const std::string& text) {
        const fs::path path = folder / name;
        std::ofstream(path, std::ios::binary) << text;
        return path;
    }

    GltfModel load(const std::string& text, const std::string& name = "model.gltf") {
        return loadGltf(write(name, text), [this](const std::string& w) { warnings.push_back(w); });
    }

    Material material(const std::string& materialText) {
        const GltfModel m = load(model("[" + materialText + "]"));
        EXPECT_EQ(m.mesh.materials.size(), 1u);
        return m.mesh.materials.at(0);
    }

    std::string error(const std::string& text) {
        return test::inputError([&] { load(text); });
    }

    fs::path folder;
    std::vector<std::string> warnings;
};

TEST_F(GltfMaterials, FactorsAreKeptForTheBackendsToDerive) {
    const Material m =
        material(R"({"name":"paint","pbrMetallicRoughness":{"baseColorFactor":[0.5,0.25,1,0.8],)"
                 R"("metallicFactor":0.3,"roughnessFactor":0.6},"emissiveFactor":[1,0.5,0],)"
                 R"("extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":4}}})");
    EXPECT_EQ(m.name, "paint");
    EXPECT_EQ(m.diffuse, vec3(0.5f, 0.25f, 1.0f));  // baseColorFactor's rgb
    EXPECT_FLOAT_EQ(m.alpha, 0.8f);                 // and its alpha
    ASSERT_TRUE(m.metallicRoughness.has_value());
    EXPECT_FLOAT_EQ(m.metallicRoughness->metallic, 0.3f);
    EXPECT_FLOAT_EQ(m.metallicRoughness->roughness, 0.6f);
    EXPECT_FLOAT_EQ(m.metallicRoughness->transmission, 0.0f);
    EXPECT_EQ(m.emissive, vec3(4.0f, 2.0f, 0.0f));  // emissiveFactor x emissiveStrength
    EXPECT_EQ(m.model, ShadingModel::Blinn);
    EXPECT_TRUE(m.fresnel);
    // Nothing of §8's derivation is precomputed: the backends do it at every hit.
    EXPECT_EQ(m.specular, vec3(0.0f));
    EXPECT_EQ(m.shininess, 1.0f);
    EXPECT_FALSE(m.reflective.has_value());
    EXPECT_EQ(m.transmissive, vec3(0.0f));
    EXPECT_FLOAT_EQ(m.ior, 1.5f);
    EXPECT_FALSE(m.thin);
    EXPECT_FALSE(m.unlit);
    // glTF's defaults: opaque, cutoff 0.5, single-sided.
    EXPECT_EQ(m.alphaMode, AlphaMode::Opaque);
    EXPECT_FLOAT_EQ(m.alphaCutoff, 0.5f);
    EXPECT_FALSE(m.doubleSided);
    for (const TextureReference* t : textureReferences(m)) EXPECT_FALSE(t->used());
    EXPECT_TRUE(warnings.empty());
}

TEST_F(GltfMaterials, FactorsAreClampedToTheirRanges) {
    const Material m =
        material(R"({"pbrMetallicRoughness":{"baseColorFactor":[2,-1,0.5,1.5],"metallicFactor":2,)"
                 R"("roughnessFactor":-1},"emissiveFactor":[-1,3,0.5],)"
                 R"("extensions":{"KHR_materials_transmission":{"transmissionFactor":1.5}}})");
    EXPECT_EQ(m.diffuse, vec3(1.0f, 0.0f, 0.5f));
    EXPECT_EQ(m.alpha, 1.0f);
    EXPECT_EQ(m.metallicRoughness->metallic, 1.0f);
    EXPECT_EQ(m.metallicRoughness->roughness, 0.0f);
    EXPECT_EQ(m.metallicRoughness->transmission, 1.0f);
    EXPECT_EQ(m.emissive, vec3(0.0f, 3.0f, 0.5f));  // not clamped above: emissive may exceed 1
}

TEST_F(GltfMaterials, AnEmptyMaterialHasGltfsDefaults) {
    const Material m = material("{}");
    EXPECT_EQ(m.diffuse, vec3(1.0f));
    EXPECT_EQ(m.alpha, 1.0f);
    ASSERT_TRUE(m.metallicRoughness.has_value());
    EXPECT_EQ(m.metallicRoughness->metallic, 1.0f);
    EXPECT_EQ(m.metallicRoughness->roughness, 1.0f);
    EXPECT_EQ(m.emissive, vec3(0.0f));
    EXPECT_FALSE(m.doubleSided);
    EXPECT_EQ(m.alphaMode, AlphaMode::Opaque);
}

TEST_F(GltfMaterials, APrimitiveWithoutAMaterialGetsGltfsDefaultMaterial) {
    const GltfModel loaded = load(model("[]", "", ""));
    ASSERT_EQ(loaded.mesh.materials.size(), 1u);
    ASSERT_EQ(loaded.mesh.triangles.size(), 1u);
    EXPECT_EQ(loaded.mesh.triangles[0].material, 0);
    const Material& m = loaded.mesh.materials[0];
    EXPECT_EQ(m.diffuse, vec3(1.0f));
    EXPECT_EQ(m.alpha, 1.0f);
    ASSERT_TRUE(m.metallicRoughness.has_value());
    EXPECT_EQ(m.metallicRoughness->metallic, 1.0f);
    EXPECT_EQ(m.metallicRoughness->roughness, 1.0f);
    EXPECT_EQ(m.metallicRoughness->transmission, 0.0f);
    EXPECT_EQ(m.model, ShadingModel::Blinn);
    EXPECT_TRUE(m.fresnel);
    EXPECT_FALSE(m.doubleSided);  // glTF's default, not umbra JSON's
    EXPECT_EQ(m.alphaMode, AlphaMode::Opaque);
    EXPECT_FALSE(m.unlit);
    EXPECT_EQ(m.emissive, vec3(0.0f));
    EXPECT_EQ(defaultGltfMaterial().doubleSided, false);
}

TEST_F(GltfMaterials, EveryTextureReferenceWithItsSetScaleAndStrength) {
    const GltfModel loaded =
        load(model(R"([{"pbrMetallicRoughness":{"baseColorTexture":{"index":0},)"
                   R"("metallicRoughnessTexture":{"index":1,"texCoord":1}},)"
                   R"("emissiveTexture":{"index":2,"texCoord":1},)"
                   R"("normalTexture":{"index":1,"scale":0.5},)"
                   R"("occlusionTexture":{"index":2,"texCoord":1,"strength":0.25},)"
                   R"("extensions":{"KHR_materials_transmission":{"transmissionFactor":0.7,)"
                   R"("transmissionTexture":{"index":0,"texCoord":1}}}}])"));
    const Material& m = loaded.mesh.materials.at(0);
    // Textures are numbered in the order materials first use them: 0, 1, 2 here.
    EXPECT_EQ(m.diffuseTexture.texture, 0);
    EXPECT_EQ(m.diffuseTexture.texCoord, 0);
    EXPECT_EQ(m.metallicRoughnessTexture.texture, 2);
    EXPECT_EQ(m.metallicRoughnessTexture.texCoord, 1);
    EXPECT_EQ(m.emissiveTexture.texture, 1);
    EXPECT_EQ(m.emissiveTexture.texCoord, 1);
    EXPECT_EQ(m.normalTexture.texture, 2);
    EXPECT_EQ(m.normalTexture.texCoord, 0);
    EXPECT_FLOAT_EQ(m.normalScale, 0.5f);
    EXPECT_EQ(m.occlusionTexture.texture, 1);
    EXPECT_EQ(m.occlusionTexture.texCoord, 1);
    EXPECT_FLOAT_EQ(m.occlusionStrength, 0.25f);
    EXPECT_EQ(m.transmissionTexture.texture, 0);
    EXPECT_EQ(m.transmissionTexture.texCoord, 1);
    EXPECT_FLOAT_EQ(m.metallicRoughness->transmission, 0.7f);
    ASSERT_EQ(loaded.mesh.textures.size(), 3u);
    ASSERT_EQ(loaded.mesh.images.size(), 1u);  // one image, decoded once
    for (const TextureReference* t : textureReferences(m))
        EXPECT_EQ(t->transform, TextureTransform{});
    EXPECT_TRUE(warnings.empty()) << warnings[0];  // no "normal maps are ignored" any more
}

TEST_F(GltfMaterials, DefaultNormalScaleAndOcclusionStrengthAreOne) {
    const Material m = material(R"({"normalTexture":{"index":0},"occlusionTexture":{"index":0}})");
    EXPECT_EQ(m.normalScale, 1.0f);
    EXPECT_EQ(m.occlusionStrength, 1.0f);
}

TEST_F(GltfMaterials, TextureTransformWithItsTexCoordOverride) {
    const Material m = material(
        R"({"pbrMetallicRoughness":{"baseColorTexture":{"index":0,"texCoord":0,"extensions":)"
        R"({"KHR_texture_transform":{"offset":[0.5,-1],"rotation":1.5,"scale":[2,3],"texCoord":1}}}},)"
        R"("emissiveTexture":{"index":0,"texCoord":1,"extensions":{"KHR_texture_transform":{"rotation":0.25}}},)"
        R"("extensions":{"KHR_materials_transmission":{"transmissionTexture":{"index":1,)"
        R"("extensions":{"KHR_texture_transform":{"offset":[0.25,0]}}}}}})");
    EXPECT_EQ(m.diffuseTexture.texCoord, 1);  // the transform's own texCoord wins
    EXPECT_EQ(m.diffuseTexture.transform.offset, vec2(0.5f, -1.0f));
    EXPECT_EQ(m.diffuseTexture.transform.rotation, 1.5f);
    EXPECT_EQ(m.diffuseTexture.transform.scale, vec2(2.0f, 3.0f));
    // Absent keys keep their defaults; without an override the reference's set stays.
    EXPECT_EQ(m.emissiveTexture.texCoord, 1);
    EXPECT_EQ(m.emissiveTexture.transform.offset, vec2(0.0f));
    EXPECT_EQ(m.emissiveTexture.transform.rotation, 0.25f);
    EXPECT_EQ(m.emissiveTexture.transform.scale, vec2(1.0f));
    // Inside an extension's texture reference too.
    EXPECT_EQ(m.transmissionTexture.texCoord, 0);
    EXPECT_EQ(m.transmissionTexture.transform.offset, vec2(0.25f, 0.0f));
    EXPECT_TRUE(warnings.empty()) << warnings[0];  // KHR_texture_transform is implemented
}

TEST_F(GltfMaterials, TextureTransformOverrideToSetTwoIsIgnoredWithAWarning) {
    const Material m =
        material(R"({"pbrMetallicRoughness":{"baseColorTexture":{"index":0,"extensions":)"
                 R"({"KHR_texture_transform":{"texCoord":2}}}}})");
    EXPECT_FALSE(m.diffuseTexture.used());
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("baseColorTexture reads TEXCOORD_2"), std::string::npos)
        << warnings[0];
}

TEST_F(GltfMaterials, MalformedTextureTransformIsAnError) {
    const std::string message = error(
        model(R"([{"name":"m","pbrMetallicRoughness":{"baseColorTexture":{"index":0,"extensions":)"
              R"({"KHR_texture_transform":{"offset":[1]}}}}}])"));
    EXPECT_NE(message.find("model.gltf: material \"m\" baseColorTexture KHR_texture_transform "
                           "offset must be 2 numbers"),
              std::string::npos)
        << message;
}

TEST_F(GltfMaterials, MagFilterNearestIsNearestElseLinear) {
    const GltfModel loaded = load(model(
        R"([{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}},"emissiveTexture":{"index":1},)"
        R"("normalTexture":{"index":2}}])"));
    ASSERT_EQ(loaded.mesh.textures.size(), 3u);
    EXPECT_EQ(loaded.mesh.textures[0].filter, Filter::Nearest);  // magFilter 9728
    EXPECT_EQ(loaded.mesh.textures[1].filter, Filter::Linear);   // 9729 (minFilter NEAREST)
    EXPECT_EQ(loaded.mesh.textures[2].filter, Filter::Linear);   // no sampler
    EXPECT_TRUE(warnings.empty());  // minFilter's mipmaps are documented, not warned
}

TEST_F(GltfMaterials, AlphaModesCutoffAndSides) {
    const GltfModel loaded = load(model(
        R"([{"alphaMode":"OPAQUE","alphaCutoff":0.2},{"alphaMode":"MASK","alphaCutoff":0.3},)"
        R"({"alphaMode":"MASK"},{"alphaMode":"BLEND","doubleSided":true},{"alphaCutoff":1.5}])"));
    const auto& m = loaded.mesh.materials;
    ASSERT_EQ(m.size(), 5u);
    EXPECT_EQ(m[0].alphaMode, AlphaMode::Opaque);
    EXPECT_EQ(m[1].alphaMode, AlphaMode::Mask);
    EXPECT_FLOAT_EQ(m[1].alphaCutoff, 0.3f);
    EXPECT_EQ(m[2].alphaMode, AlphaMode::Mask);
    EXPECT_FLOAT_EQ(m[2].alphaCutoff, 0.5f);
    EXPECT_EQ(m[3].alphaMode, AlphaMode::Blend);
    EXPECT_TRUE(m[3].doubleSided);
    EXPECT_FALSE(m[2].doubleSided);
    EXPECT_EQ(m[4].alphaCutoff, 1.0f);  // clamped to scene-format's [0, 1]
    const std::string message = error(model(R"([{"alphaMode":"CUTOUT"}])"));
    EXPECT_NE(message.find("materials[0].alphaMode \"CUTOUT\" is not OPAQUE, MASK or BLEND"),
              std::string::npos)
        << message;
}

TEST_F(GltfMaterials, TransmissionIsThinUnlessAVolumeHasThickness) {
    const GltfModel loaded =
        load(model(R"([{"extensions":{"KHR_materials_transmission":{"transmissionFactor":0.7}}},)"
                   R"({"extensions":{"KHR_materials_transmission":{"transmissionFactor":1},)"
                   R"("KHR_materials_volume":{"thicknessFactor":0.5}}},)"
                   R"({"extensions":{"KHR_materials_transmission":{"transmissionFactor":1},)"
                   R"("KHR_materials_volume":{"thicknessFactor":0}}},)"
                   R"({"extensions":{"KHR_materials_volume":{"thicknessFactor":0.5}}}])"));
    const auto& m = loaded.mesh.materials;
    ASSERT_EQ(m.size(), 4u);
    EXPECT_FLOAT_EQ(m[0].metallicRoughness->transmission, 0.7f);
    EXPECT_TRUE(m[0].thin);  // transmissive without a volume: thin-walled
    EXPECT_FLOAT_EQ(m[1].metallicRoughness->transmission, 1.0f);
    EXPECT_FALSE(m[1].thin);
    EXPECT_TRUE(m[2].thin);   // thickness 0: thin
    EXPECT_FALSE(m[3].thin);  // not transmissive: nothing to be thin about
    EXPECT_EQ(m[3].metallicRoughness->transmission, 0.0f);
    EXPECT_TRUE(warnings.empty()) << warnings[0];
}

TEST_F(GltfMaterials, IorFromKhrMaterialsIor) {
    const GltfModel loaded = load(model(
        R"([{"extensions":{"KHR_materials_ior":{"ior":1.33}}},{"extensions":{"KHR_materials_ior":{}}},)"
        R"({"extensions":{"KHR_materials_ior":{"ior":0}}},{"extensions":{"KHR_materials_ior":{"ior":0}}},)"
        R"({"extensions":{"KHR_materials_ior":{"ior":0.8}}}])"));
    const auto& m = loaded.mesh.materials;
    EXPECT_FLOAT_EQ(m[0].ior, 1.33f);
    EXPECT_FLOAT_EQ(m[4].ior, 0.8f);  // below glTF's 1, but within umbra's > 0 (shading.md §7)
    EXPECT_FLOAT_EQ(m[1].ior, 1.5f);
    // 0, glTF's specular-glossiness compatibility mode, is not implemented: 1.5, one warning.
    EXPECT_FLOAT_EQ(m[2].ior, 1.5f);
    EXPECT_FLOAT_EQ(m[3].ior, 1.5f);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("KHR_materials_ior ior 0"), std::string::npos) << warnings[0];
    const std::string message =
        error(model(R"([{"extensions":{"KHR_materials_ior":{"ior":-1}}}])"));
    EXPECT_NE(
        message.find("materials[0].extensions.KHR_materials_ior.ior must be 0 or a positive float"),
        std::string::npos)
        << message;
}

TEST_F(GltfMaterials, UnlitMaterial) {
    const GltfModel loaded = load(model(R"([{"extensions":{"KHR_materials_unlit":{}}},{}])",
                                        R"(,"extensionsUsed":["KHR_materials_unlit"])"));
    EXPECT_TRUE(loaded.mesh.materials[0].unlit);
    EXPECT_FALSE(loaded.mesh.materials[1].unlit);
    EXPECT_TRUE(warnings.empty()) << warnings[0];
}

TEST_F(GltfMaterials, VolumeAttenuationIsWarnedOncePerFile) {
    load(model(R"([{"extensions":{"KHR_materials_transmission":{"transmissionFactor":1},)"
               R"("KHR_materials_volume":{"thicknessFactor":1,"attenuationDistance":0.5}}},)"
               R"({"extensions":{"KHR_materials_volume":{"attenuationColor":[1,0.5,0.5]}}}])"));
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("model.gltf: ignoring KHR_materials_volume attenuationDistance"),
              std::string::npos)
        << warnings[0];
    warnings.clear();
    // Written with the values that attenuate nothing: no warning.
    load(model(R"([{"extensions":{"KHR_materials_volume":{"attenuationColor":[1,1,1]}}}])"),
         "white.gltf");
    EXPECT_TRUE(warnings.empty()) << warnings[0];
}

TEST_F(GltfMaterials, EveryUnimplementedExtensionIsWarnedOnceByName) {
    // Sheen and clearcoat on two materials and in extensionsUsed; basisu on a texture (with a
    // PNG fallback) and variants at the root, listed nowhere else; specular inside an
    // extension's texture reference; and implemented ones, which are not warned.
    std::string text = model(
        R"([{"extensions":{"KHR_materials_sheen":{},"KHR_materials_clearcoat":{},)"
        R"("KHR_materials_transmission":{"transmissionTexture":{"index":0,"extensions":)"
        R"({"KHR_materials_specular":{"specularFactor":0.5}}}}}},)"
        R"({"extensions":{"KHR_materials_sheen":{},"KHR_materials_clearcoat":{},"KHR_materials_ior":{}}}])",
        R"(,"extensionsUsed":["KHR_materials_sheen","KHR_materials_clearcoat",)"
        R"("KHR_texture_transform","KHR_materials_transmission","KHR_materials_ior","KHR_lights_punctual"],)"
        R"("extensions":{"KHR_materials_variants":{"variants":[]}})");
    text.replace(text.find(R"({"source":0,"sampler":0})"), 24,
                 R"({"source":0,"sampler":0,"extensions":{"KHR_texture_basisu":{"source":0}}})");
    load(text);
    std::map<std::string, int> named;
    for (const std::string& w : warnings) {
        EXPECT_NE(w.find("/model.gltf: ignoring the glTF extension \""), std::string::npos) << w;
        const std::size_t open = w.find('"');
        named[w.substr(open + 1, w.find('"', open + 1) - open - 1)]++;
    }
    EXPECT_EQ(named, (std::map<std::string, int>{{"KHR_materials_clearcoat", 1},
                                                 {"KHR_materials_sheen", 1},
                                                 {"KHR_materials_specular", 1},
                                                 {"KHR_materials_variants", 1},
                                                 {"KHR_texture_basisu", 1}}));
    EXPECT_EQ(warnings.size(), 5u);
}

TEST_F(GltfMaterials, ImplementedExtensionsMayBeRequired) {
    const GltfModel loaded = load(model(
        "[{}]", R"(,"extensionsRequired":["KHR_lights_punctual","KHR_materials_emissive_strength",)"
                R"("KHR_mesh_quantization","KHR_texture_transform","KHR_materials_transmission",)"
                R"("KHR_materials_ior","KHR_materials_unlit","KHR_materials_volume"],)"
                R"("extensionsUsed":["KHR_lights_punctual","KHR_materials_emissive_strength",)"
                R"("KHR_mesh_quantization","KHR_texture_transform","KHR_materials_transmission",)"
                R"("KHR_materials_ior","KHR_materials_unlit","KHR_materials_volume"])"));
    EXPECT_EQ(loaded.mesh.triangles.size(), 1u);
    EXPECT_TRUE(warnings.empty()) << warnings[0];
}

TEST_F(GltfMaterials, UnimplementedRequiredExtensionsAreRefusedByName) {
    for (const std::string name : {"KHR_materials_sheen", "KHR_texture_basisu",
                                   "EXT_meshopt_compression", "KHR_materials_variants"}) {
        const std::string message =
            error(model("[{}]", R"(,"extensionsRequired":[")" + name + R"("],"extensionsUsed":[")" +
                                    name + "\"]"));
        EXPECT_NE(message.find("model.gltf: requires the glTF extension \"" + name +
                               "\", which umbra does not implement"),
                  std::string::npos)
            << message;
    }
}

// ---- Lights and the tone map (shading.md §8) ---------------------------------------------

TEST_F(GltfMaterials, LightIntensityIsDividedByPi) {
    std::string text = model(
        "[{}]",
        R"(,"extensions":{"KHR_lights_punctual":{"lights":[)"
        R"({"type":"point","color":[1,0.5,0.25],"intensity":10},{"type":"directional","intensity":2}]}})");
    text.replace(
        text.find(R"("nodes":[{"mesh":0}])"), 20,
        R"("nodes":[{"mesh":0},{"translation":[0,0,3],"extensions":{"KHR_lights_punctual":{"light":0}}},)"
        R"({"extensions":{"KHR_lights_punctual":{"light":1}}}])");
    text.replace(text.find(R"("scenes":[{"nodes":[0]}])"), 24, R"("scenes":[{"nodes":[0,1,2]}])");
    const GltfModel lit = load(text, "lit.gltf");
    ASSERT_EQ(lit.lights.size(), 2u);
    // A 10 cd point light: D_L = S_L = C * 10 / pi, with inverse-square falloff.
    EXPECT_TRUE(near(lit.lights[0].diffuse, vec3(10.0f, 5.0f, 2.5f) / kPi));
    EXPECT_TRUE(near(lit.lights[0].specular, vec3(10.0f, 5.0f, 2.5f) / kPi));
    EXPECT_EQ(lit.lights[0].attenuation, vec3(0.0f, 0.0f, 1.0f));
    EXPECT_TRUE(near(lit.lights[1].diffuse, vec3(2.0f / kPi)));  // 2 lux
    EXPECT_EQ(lit.lights[1].attenuation, vec3(1.0f, 0.0f, 0.0f));
}

TEST_F(GltfMaterials, AGltfOnItsOwnIsToneMappedWithPbrNeutral) {
    const fs::path file = write("model.gltf", model("[{}]"));
    const Scene scene = loadScene(file, [](const std::string&) {});
    EXPECT_EQ(scene.toneMap, ToneMap::PbrNeutral);
    EXPECT_EQ(scene.exposure, 0.0f);
}

TEST_F(GltfMaterials, AGltfMeshInAJsonSceneKeepsTheScenesOutput) {
    write("model.gltf", model("[{}]"));
    const fs::path plain = write("plain.json", R"({"camera":{"position":[0,0,5],"target":[0,0,0]},
        "objects":[{"type":"mesh","file":"model.gltf"}]})");
    const Scene defaults = loadScene(plain, [](const std::string&) {});
    EXPECT_EQ(defaults.toneMap, ToneMap::Clamp);
    EXPECT_EQ(defaults.exposure, 0.0f);
    ASSERT_EQ(defaults.materials.size(), 1u);
    EXPECT_TRUE(defaults.materials[0].metallicRoughness.has_value());  // the glTF's material
    const fs::path own = write("own.json", R"({"camera":{"position":[0,0,5],"target":[0,0,0]},
        "output":{"toneMap":"aces","exposure":1.5},
        "objects":[{"type":"mesh","file":"model.gltf"}]})");
    const Scene aces = loadScene(own, [](const std::string&) {});
    EXPECT_EQ(aces.toneMap, ToneMap::Aces);
    EXPECT_EQ(aces.exposure, 1.5f);
}

TEST_F(GltfMaterials, SixteenBitPngTextureReachesTheMeshReduced) {
    write("tex.png", pngFile(2, 1, 16, 2, {samples16({16448, 32768, 65535, 1000, 40000, 0})}));
    const GltfModel loaded =
        load(model(R"([{"pbrMetallicRoughness":{"baseColorTexture":{"index":2}}}])"));
    ASSERT_EQ(loaded.mesh.images.size(), 1u);
    EXPECT_EQ(
        loaded.mesh.images[0].rgba,
        (std::vector<std::uint8_t>{64, 128, 255, 255, reduced(1000), reduced(40000), 0, 255}));
}

}  // namespace
}  // namespace umbra
