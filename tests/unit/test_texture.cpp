// shading.md §3a: texture decoding (libpng, libjpeg-turbo), the sRGB table, bilinear
// filtering with each wrap mode, texture coordinates and vertex colours, on both backends.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "encode_image.h"
#include "pack/pack.h"
#include "scene/image_decode.h"
#include "support/both_backends.h"

namespace umbra {
namespace {

using test::expectVec;

// ---- Decoding ------------------------------------------------------------------------------

TEST(DecodeImage, PngKeepsEveryByteOfRgba) {
    const std::vector<std::uint8_t> rgba = {255, 0, 0, 255, 0, 255, 0, 128,
                                            0, 0, 255, 0, 10, 20, 30, 40};
    const TextureImage image = decodeImage(test::encodePng(2, 2, 4, rgba), "a.png");
    EXPECT_EQ(image.name, "a.png");
    EXPECT_EQ(image.width, 2);
    EXPECT_EQ(image.height, 2);
    EXPECT_EQ(image.rgba, rgba);
}

TEST(DecodeImage, PngWithoutAlphaOrColourIsExpandedToOpaqueRgba) {
    const TextureImage rgb = decodeImage(test::encodePng(2, 1, 3, {1, 2, 3, 4, 5, 6}), "rgb.png");
    EXPECT_EQ(rgb.rgba, (std::vector<std::uint8_t>{1, 2, 3, 255, 4, 5, 6, 255}));
    const TextureImage grey = decodeImage(test::encodePng(2, 1, 1, {7, 200}), "grey.png");
    EXPECT_EQ(grey.rgba, (std::vector<std::uint8_t>{7, 7, 7, 255, 200, 200, 200, 255}));
}

TEST(DecodeImage, JpegOfOneColourComesBackNearIt) {
    std::vector<std::uint8_t> rgb;
    for (int i = 0; i < 16 * 8; ++i) rgb.insert(rgb.end(), {200, 100, 50});
    const TextureImage image = decodeImage(test::encodeJpeg(16, 8, 3, rgb), "a.jpg");
    ASSERT_EQ(image.width, 16);
    ASSERT_EQ(image.height, 8);
    ASSERT_EQ(image.rgba.size(), 16u * 8u * 4u);
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
        EXPECT_NEAR(image.rgba[i], 200, 3);
        EXPECT_NEAR(image.rgba[i + 1], 100, 3);
        EXPECT_NEAR(image.rgba[i + 2], 50, 3);
        EXPECT_EQ(image.rgba[i + 3], 255);
    }
}

void expectRefused(const std::string& bytes, const std::string& name, const std::string& why) {
    try {
        decodeImage(bytes, name);
        ADD_FAILURE() << "decoded " << name;
    } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_TRUE(message.starts_with(name + ": cannot decode the texture: ")) << message;
        EXPECT_NE(message.find(why), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

TEST(DecodeImage, AnythingElseIsOneLineNamingIt) {
    expectRefused("BM\x10\x00\x00\x00", "a.bmp", "not a PNG or JPEG file");
    expectRefused("", "empty.png", "not a PNG or JPEG file");
    const std::string png = test::encodePng(4, 4, 4, std::vector<std::uint8_t>(64, 9));
    expectRefused(png.substr(0, 40), "cut.png", "");
    expectRefused(std::string("\xff\xd8\xff\xe0", 4) + std::string(64, '\x01'), "junk.jpg", "");
}

TEST(DecodeImage, TexturesAboveTheLimitAreRefused) {
    const std::vector<std::uint8_t> row(3 * (kMaxTextureSide + 1), 0);
    expectRefused(test::encodePng(kMaxTextureSide + 1, 1, 1, row), "wide.png",
                  "larger than umbra's limit");
    // Refused from the header, before libjpeg sizes its own buffers by it.
    expectRefused(test::encodeJpeg(kMaxTextureSide + 1, 1, 3, row), "wide.jpg",
                  "larger than umbra's limit");
}

// PNG's chunk checksum (ISO 3309 CRC-32), for a header edited in a test.
std::uint32_t crc32(std::string_view bytes) {
    std::uint32_t crc = 0xffffffffu;
    for (const char byte : bytes) {
        crc ^= static_cast<unsigned char>(byte);
        for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

void putBigEndian(std::string& bytes, std::size_t at, std::uint32_t value, int size) {
    for (int i = 0; i < size; ++i) {
        bytes[at + static_cast<std::size_t>(i)] =
            static_cast<char>((value >> (8 * (size - 1 - i))) & 0xffu);
    }
}

// README "Limits": a small file whose header claims 65535 x 65535 pixels (16 GiB of RGBA) is
// refused from the header, before anything is allocated or decoded. libjpeg itself stops at
// 65500 per side, so the JPEG claims that.
TEST(DecodeImage, HeadersOf65535By65535AreRefusedBeforeDecoding) {
    const std::string why = "65535x65535 is larger than umbra's limit of 16384 per side and 2^26 "
                            "texels";
    std::string png = test::encodePng(2, 2, 3, std::vector<std::uint8_t>(12, 9));
    // IHDR: length (4), "IHDR" (4), width (4) at 16, height (4) at 20, ..., its CRC at 29.
    ASSERT_EQ(png.substr(12, 4), "IHDR");
    putBigEndian(png, 16, 65535, 4);
    putBigEndian(png, 20, 65535, 4);
    putBigEndian(png, 29, crc32(std::string_view(png).substr(12, 17)), 4);
    expectRefused(png, "huge.png", why);

    std::vector<std::uint8_t> rgb(16 * 8 * 3, 100);
    std::string jpeg = test::encodeJpeg(16, 8, 3, rgb);
    const std::size_t sof = jpeg.find("\xff\xc0");
    ASSERT_NE(sof, std::string::npos);
    // SOF0: marker (2), length (2), precision (1), height (2), width (2).
    putBigEndian(jpeg, sof + 5, 65500, 2);
    putBigEndian(jpeg, sof + 7, 65500, 2);
    expectRefused(jpeg, "huge.jpg",
                  "65500x65500 is larger than umbra's limit of 16384 per side and 2^26 texels");
    putBigEndian(jpeg, sof + 5, 65535, 2);
    putBigEndian(jpeg, sof + 7, 65535, 2);
    expectRefused(jpeg, "huge.jpg", "Maximum supported image dimension is 65500 pixels");
}

// README "Limits": a chunk's header claiming 2 GB (found by tests/fuzz's image target: libpng
// allocated it before reading) is refused before libpng reads the file.
TEST(DecodeImage, PngChunkClaimingGigabytesIsRefused) {
    const std::string png = test::encodePng(2, 2, 3, std::vector<std::uint8_t>(12, 9));
    // After the signature (8) and IHDR (25): an iTXt chunk whose length says 0x7a000000.
    std::string bomb = png.substr(0, 33) + std::string("\x7a\x00\x00\x00iTXt", 8) +
                       std::string(64, 'c') + png.substr(33);
    expectRefused(bomb, "bomb.png",
                  "its \"iTXt\" chunk claims 2046820352 bytes, more than the file holds");
}

TEST(DecodeImage, TruncatedJpegIsRefusedNotPaddedWithGrey) {
    std::vector<std::uint8_t> rgb;
    for (int i = 0; i < 64 * 64; ++i) rgb.insert(rgb.end(), {std::uint8_t(i), std::uint8_t(i / 64), 7});
    const std::string jpeg = test::encodeJpeg(64, 64, 3, rgb);
    expectRefused(jpeg.substr(0, jpeg.size() / 2), "cut.jpg", "the data ends before the last pixel");
}

// ---- Sampling ------------------------------------------------------------------------------

using test::fourColours;

const vec3 kRed(1, 0, 0), kGreen(0, 1, 0), kBlue(0, 0, 1), kWhite(1, 1, 1);

// What one camera ray sees of a triangle whose corners all have texture coordinates `uv`:
// the texel itself (ambient 1 x ambient colour 1 x Cv x texel, no other light).
class Sampling : public test::BothBackends {
protected:
    vec3 sample(vec2 uv, Wrap wrapS, Wrap wrapT = Wrap::Repeat, vec3 color = vec3(1.0f),
                const TextureImage& image = fourColours()) const {
        Scene scene = test::onePixelScene();
        scene.ambient = vec3(1.0f);
        scene.images.push_back(image);
        scene.textures.push_back(Texture{0, wrapS, wrapT});
        Material m = test::material(vec3(0.0f));
        m.ambient = vec3(1.0f);
        m.diffuseTexture.texture = 0;
        scene.materials.push_back(m);
        Triangle triangle{{vec3(-1, -1, 0), vec3(1, -1, 0), vec3(0, 1, 0)}, std::nullopt, 0};
        triangle.texcoords[0] = std::array{uv, uv, uv};
        triangle.colors = std::array{color, color, color};
        scene.triangles.push_back(triangle);
        return renderOnePixel(scene);
    }
};
UMBRA_ON_BOTH_BACKENDS(Sampling);

// Interpolating three equal corners may move uv by an ulp: hence the tolerance.
constexpr float kEps = 1e-4f;

TEST_P(Sampling, TexelCentresGiveTheTexel) {
    expectVec(sample({0.25f, 0.25f}, Wrap::Repeat), kRed, kEps);
    expectVec(sample({0.75f, 0.25f}, Wrap::Repeat), kGreen, kEps);
    expectVec(sample({0.25f, 0.75f}, Wrap::Repeat), kBlue, kEps);
    expectVec(sample({0.75f, 0.75f}, Wrap::Repeat), kWhite, kEps);
}

TEST_P(Sampling, BetweenCentresIsBilinear) {
    expectVec(sample({0.5f, 0.25f}, Wrap::Clamp), {0.5f, 0.5f, 0.0f}, kEps);
    expectVec(sample({0.25f, 0.5f}, Wrap::Clamp), {0.5f, 0.0f, 0.5f}, kEps);
    // A quarter of the way from red towards green: x = 0.375 * 2 - 0.5 = 0.25.
    expectVec(sample({0.375f, 0.25f}, Wrap::Clamp), {0.75f, 0.25f, 0.0f}, kEps);
    expectVec(sample({0.5f, 0.5f}, Wrap::Clamp), {0.5f, 0.5f, 0.5f}, kEps);
}

TEST_P(Sampling, RepeatWrapsAroundBothWays) {
    expectVec(sample({1.25f, 0.25f}, Wrap::Repeat), kRed, kEps);
    expectVec(sample({-0.25f, 0.25f}, Wrap::Repeat), kGreen, kEps);
    expectVec(sample({7.75f, -2.25f}, Wrap::Repeat, Wrap::Repeat), kWhite, kEps);
    // On the edge u = 0 the last and first columns blend.
    expectVec(sample({0.0f, 0.25f}, Wrap::Repeat), {0.5f, 0.5f, 0.0f}, kEps);
}

TEST_P(Sampling, ClampHoldsTheEdgeTexel) {
    expectVec(sample({0.0f, 0.25f}, Wrap::Clamp), kRed, kEps);
    expectVec(sample({-3.0f, 0.25f}, Wrap::Clamp), kRed, kEps);
    expectVec(sample({5.0f, 0.25f}, Wrap::Clamp), kGreen, kEps);
}

TEST_P(Sampling, MirrorReflectsEveryOtherPeriod) {
    expectVec(sample({1.25f, 0.25f}, Wrap::Mirror), kGreen, kEps);   // 1.25 mirrors to 0.75
    expectVec(sample({-0.25f, 0.25f}, Wrap::Mirror), kRed, kEps);    // -0.25 mirrors to 0.25
    expectVec(sample({2.25f, 0.25f}, Wrap::Mirror), kRed, kEps);     // a whole period on
    expectVec(sample({0.25f, 1.25f}, Wrap::Repeat, Wrap::Mirror), kBlue, kEps);
    // At u = 1 the mirror meets itself: the edge texel, unblended.
    expectVec(sample({1.0f, 0.25f}, Wrap::Mirror), kGreen, kEps);
}

TEST_P(Sampling, EachAxisHasItsOwnWrapMode) {
    expectVec(sample({1.25f, 1.25f}, Wrap::Repeat, Wrap::Clamp), kBlue, kEps);
    expectVec(sample({1.25f, 1.25f}, Wrap::Clamp, Wrap::Repeat), kGreen, kEps);
}

TEST_P(Sampling, VertexColourMultipliesTheTexel) {
    expectVec(sample({0.75f, 0.75f}, Wrap::Repeat, Wrap::Repeat, {0.5f, 0.25f, 1.0f}),
              {0.5f, 0.25f, 1.0f}, kEps);
}

TEST_P(Sampling, CoordinatesBeyond1e30ReadAsZero) {
    // uv (0, 0) with repeat: the four texels' mean.
    expectVec(sample({3e30f, -1e38f}, Wrap::Repeat), vec3(0.5f), kEps);
}

TEST_P(Sampling, MidRangeCodesAreDecodedFromSrgb) {
    TextureImage grey;
    grey.width = 1;
    grey.height = 1;
    grey.rgba = {128, 188, 10, 255};
    expectVec(sample({0.5f, 0.5f}, Wrap::Repeat, Wrap::Repeat, vec3(1.0f), grey),
              {0.2158605f, 0.5028865f, 10.0f / 255.0f / 12.92f}, 1e-6f);
}

// The table both backends decode with: the sRGB transfer function at each 8-bit code.
TEST(SrgbTable, IsTheTransferFunction) {
    const PackedScene packed = pack(test::onePixelScene());
    ASSERT_EQ(packed.texels.size(), std::size_t{gpu::kSrgbTableTexels});  // no images
    const auto at = [&](int code) { return glm::uintBitsToFloat(packed.texels[code]); };
    EXPECT_EQ(at(0), 0.0f);
    EXPECT_EQ(at(255), 1.0f);
    EXPECT_NEAR(at(10), 10.0f / 255.0f / 12.92f, 1e-7f);  // the linear toe
    EXPECT_NEAR(at(128), 0.2158605f, 1e-6f);
    EXPECT_NEAR(at(188), 0.5028865f, 1e-6f);
    for (int code = 1; code < 256; ++code) EXPECT_LT(at(code - 1), at(code)) << code;
}

// ---- Interpolation across a textured, coloured triangle -------------------------------------

class TexturedTriangle : public test::BothBackends {};
UMBRA_ON_BOTH_BACKENDS(TexturedTriangle);

// An orthographic 2x2 image of [-1, 1]^2, inside one triangle whose corner attributes are
// affine in x and y, so they interpolate to exactly those functions: uv = ((x + 1) / 2,
// (1 - y) / 2), which puts each pixel centre on a texel centre, and a vertex colour of
// (1, g, 1) with g = 1 - (x + 1) / 4: 0.875 in the left column, 0.625 in the right.
Scene triangleScene(Material m) {
    Scene scene = test::onePixelScene();
    scene.camera.projection = Projection::Orthographic;
    scene.camera.orthoHeight = 2.0f;
    scene.camera.width = 2;
    scene.camera.height = 2;
    scene.ambient = vec3(1.0f);
    scene.images.push_back(fourColours());
    scene.textures.push_back(Texture{0, Wrap::Clamp, Wrap::Clamp});
    scene.materials.push_back(m);
    Triangle triangle{{vec3(-1, 1, 0), vec3(-1, -3, 0), vec3(3, 1, 0)}, std::nullopt, 0};
    triangle.texcoords[0] = std::array{vec2(0, 0), vec2(0, 2), vec2(2, 0)};
    triangle.texcoords[1] = std::array{vec2(0.75f), vec2(0.75f), vec2(0.75f)};
    triangle.colors = std::array{vec3(1), vec3(1), vec3(1, 0, 1)};
    scene.triangles.push_back(triangle);
    return scene;
}

TEST_P(TexturedTriangle, PixelsSeeTheirTexelsTimesTheVertexColour) {
    Material m = test::material(vec3(0.0f));
    m.ambient = vec3(1.0f);
    m.diffuseTexture.texture = 0;
    const Image image = render(triangleScene(m));
    expectVec(image.at(0, 0), kRed, kEps);
    expectVec(image.at(1, 0), {0.0f, 0.625f, 0.0f}, kEps);
    expectVec(image.at(0, 1), kBlue, kEps);
    expectVec(image.at(1, 1), {1.0f, 0.625f, 1.0f}, kEps);
}

TEST_P(TexturedTriangle, EmissiveTextureReadsItsOwnCoordinateSetWithoutVertexColour) {
    Material m = test::material(vec3(0.0f));
    m.emissive = vec3(0.5f);
    m.emissiveTexture.texture = 0;
    m.emissiveTexture.texCoord = 1;  // constant (0.75, 0.75): the white texel
    const Image image = render(triangleScene(m));
    for (int y = 0; y < 2; ++y) {
        for (int x = 0; x < 2; ++x) expectVec(image.at(x, y), vec3(0.5f), kEps);
    }
}

TEST_P(TexturedTriangle, DiffuseTextureIsLitLikeTheDiffuseColour) {
    Material m = test::material(vec3(0.5f));
    m.diffuseTexture.texture = 0;
    Scene scene = triangleScene(m);
    scene.ambient = vec3(0.0f);
    scene.lights.push_back(test::directionalLight({0, 0, -1}));
    const Image image = render(scene);
    expectVec(image.at(0, 0), {0.5f, 0.0f, 0.0f}, kEps);
    expectVec(image.at(1, 0), {0.0f, 0.5f * 0.625f, 0.0f}, kEps);
}

// ---- Packing -------------------------------------------------------------------------------

TEST(PackTextures, ImagesAreStoredOnceAndTrianglesWithoutAttributesCarryNone) {
    Material m = test::material(vec3(1.0f));
    m.diffuseTexture.texture = 1;
    m.emissiveTexture.texture = 0;
    m.occlusionTexture.texture = 0;  // the same texture as data: one more use
    Scene scene = triangleScene(m);
    scene.textures.push_back(Texture{0, Wrap::Mirror, Wrap::Repeat});  // the same image
    scene.triangles.push_back({{vec3(5, 0, 0), vec3(6, 0, 0), vec3(5, 1, 0)}, std::nullopt, 0});
    const PackedScene packed = pack(scene);
    const int first = gpu::kSrgbTableTexels;  // the images after the sRGB table
    ASSERT_EQ(packed.texels.size(), first + 4u);
    EXPECT_EQ(packed.texels[first], 0xff0000ffu);  // red: R in the lowest byte
    EXPECT_EQ(packed.texels[first + 3], 0xffffffffu);
    // One GPU texture per use, in the order the material meets them: diffuse, emissive,
    // normal, occlusion; their image starts at the first texel after the table.
    ASSERT_EQ(packed.textures.size(), 3u);
    EXPECT_EQ(packed.textures[0].image, glm::ivec4(2, 2, first, 0));
    EXPECT_EQ(packed.textures[0].sampling,
              glm::ivec4(gpu::kWrapMirror, gpu::kWrapRepeat, gpu::kFilterLinear, gpu::kTexelsSrgb));
    EXPECT_EQ(packed.textures[0].transformU, glm::vec4(1, 0, 0, 0));
    EXPECT_EQ(packed.textures[0].transformV, glm::vec4(0, 1, 0, 0));
    EXPECT_EQ(packed.textures[1].sampling,
              glm::ivec4(gpu::kWrapClamp, gpu::kWrapClamp, gpu::kFilterLinear, gpu::kTexelsSrgb));
    EXPECT_EQ(packed.textures[2].sampling.w, gpu::kTexelsLinear);
    EXPECT_EQ(packed.materials[0].textures, glm::ivec4(0, 1, gpu::kNoTexture, 2));
    EXPECT_EQ(packed.materials[0].dataTextures,
              glm::ivec4(gpu::kNoTexture, gpu::kNoTexture, gpu::kNoTexture, gpu::kNoTexture));
    EXPECT_EQ(packed.triangleAttributes.size(), 1u);
    int plain = 0;
    for (const gpu::Triangle& t : packed.triangles) plain += t.info.z == gpu::kNoAttributes;
    EXPECT_EQ(plain, 1);
}

}  // namespace
}  // namespace umbra
