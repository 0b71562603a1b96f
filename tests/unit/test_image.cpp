// host/image: the 8-bit form of shading.md §5, the writers of cli.md, the agreement
// figures of shading.md §6.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "base/errors.h"
#include "image/agreement.h"
#include "image/image.h"
#include "image/write.h"

// Static, so that it cannot clash with a copy inside umbra_image.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

namespace umbra {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

Image solid(int width, int height, glm::vec3 color, ImageKind kind = ImageKind::Color) {
    Image image(width, height, kind);
    for (glm::vec3& p : image.pixels) p = color;
    return image;
}

// One pixel's bytes of a 1x1 image.
Bytes eightBit(glm::vec3 color, Encoding encoding, ImageKind kind = ImageKind::Color) {
    return toEightBit(solid(1, 1, color, kind), encoding);
}

int linearByte(float c) {
    return eightBit(glm::vec3(c), Encoding::Linear)[0];
}
int srgbByte(float c) {
    return eightBit(glm::vec3(c), Encoding::Srgb)[0];
}

// The colour a value of n 8-bit levels comes from.
float levels(int n) {
    return static_cast<float>(n) / 255.0f;
}

Bytes readFile(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Bytes asBytes(const std::string& text) {
    return Bytes(text.begin(), text.end());
}

float littleEndianFloat(const Bytes& bytes, std::size_t offset) {
    std::uint32_t bits = 0;
    for (int i = 0; i < 4; ++i) bits |= std::uint32_t{bytes[offset + i]} << (8 * i);
    float value = 0.0f;
    std::memcpy(&value, &bits, sizeof value);
    return value;
}

// ---- Image ------------------------------------------------------------------------------

TEST(Image, ConstructorZeroFillsEveryPixel) {
    const Image image(3, 2, ImageKind::Depth);
    EXPECT_EQ(image.width, 3);
    EXPECT_EQ(image.height, 2);
    EXPECT_EQ(image.kind, ImageKind::Depth);
    ASSERT_EQ(image.pixels.size(), 6u);
    for (const glm::vec3& p : image.pixels) EXPECT_EQ(p, glm::vec3(0.0f));
}

TEST(Image, AtAddressesRowsFromTheTop) {
    Image image(3, 2);
    image.at(2, 1) = glm::vec3(1.0f);
    EXPECT_EQ(image.pixels[5], glm::vec3(1.0f));  // y * width + x = 1 * 3 + 2
}

// ---- shading.md §5: sRGB -----------------------------------------------------------------

TEST(Srgb, EndpointsAreZeroAndFull) {
    EXPECT_EQ(encodeSrgb(0.0f), 0.0f);
    EXPECT_NEAR(encodeSrgb(1.0f), 1.0f, 1e-6f);  // 1.055 - 0.055
    EXPECT_EQ(srgbByte(0.0f), 0);
    EXPECT_EQ(srgbByte(1.0f), 255);
}

TEST(Srgb, HalfLinearIs188) {
    // 1.055 * 0.5^(1/2.4) - 0.055 = 0.735357; * 255 = 187.516 -> 188.
    EXPECT_NEAR(encodeSrgb(0.5f), 0.735357f, 1e-6f);
    EXPECT_EQ(srgbByte(0.5f), 188);
}

TEST(Srgb, LinearSegmentRunsUpToAndIncluding0_0031308) {
    EXPECT_EQ(encodeSrgb(0.0031308f), 12.92f * 0.0031308f);  // 0.04045
    EXPECT_EQ(encodeSrgb(0.001f), 12.92f * 0.001f);          // 0.01292
    // Just above the boundary the power segment takes over and meets the line there.
    const float above = std::nextafter(0.0031308f, 1.0f);
    EXPECT_EQ(encodeSrgb(above), 1.055f * std::pow(above, 1.0f / 2.4f) - 0.055f);
    EXPECT_NEAR(encodeSrgb(above), 0.04045f, 1e-5f);
    EXPECT_EQ(srgbByte(0.0031308f), 10);  // 0.04045 * 255 = 10.31
    EXPECT_EQ(srgbByte(0.001f), 3);       // 0.01292 * 255 = 3.29
    EXPECT_EQ(srgbByte(0.01f), 25);       // 0.09985 * 255 = 25.46
}

// ---- shading.md §5: round(255 * e(c)) ----------------------------------------------------

TEST(EightBit, LinearHalfRoundsAwayFromZeroTo128) {
    EXPECT_EQ(linearByte(0.5f), 128);  // 127.5
    EXPECT_EQ(linearByte(0.25f), 64);  // 63.75
    EXPECT_EQ(linearByte(0.2f), 51);   // 51.0
    EXPECT_EQ(linearByte(levels(131)), 131);
}

TEST(EightBit, ChannelsStayInOrder) {
    EXPECT_EQ(eightBit(glm::vec3(1.0f, 0.0f, 0.5f), Encoding::Linear), (Bytes{255, 0, 128}));
}

TEST(EightBit, OutOfRangeColoursAreClampedFirst) {
    for (Encoding encoding : {Encoding::Linear, Encoding::Srgb}) {
        const float inf = std::numeric_limits<float>::infinity();
        const float nan = std::numeric_limits<float>::quiet_NaN();
        EXPECT_EQ(eightBit(glm::vec3(1.5f, -0.5f, 1000.0f), encoding), (Bytes{255, 0, 255}));
        EXPECT_EQ(eightBit(glm::vec3(inf, -inf, nan), encoding), (Bytes{255, 0, 0}));
    }
}

TEST(EightBit, EncodingAppliesToColourOnly) {
    EXPECT_EQ(eightBit(glm::vec3(0.5f), Encoding::Srgb, ImageKind::Normal), (Bytes{128, 128, 128}));
    EXPECT_EQ(eightBit(glm::vec3(0.5f), Encoding::Srgb, ImageKind::Shadow), (Bytes{128, 128, 128}));
}

TEST(EightBit, NormalAndShadowAreRound255TimesTheValue) {
    // 0.5 * N + 0.5 for N = (-1, 0, 1).
    EXPECT_EQ(eightBit(glm::vec3(0.0f, 0.5f, 1.0f), Encoding::Linear, ImageKind::Normal),
              (Bytes{0, 128, 255}));
    // Two lights of three visible: 2/3 * 255 = 170.
    EXPECT_EQ(eightBit(glm::vec3(2.0f / 3.0f), Encoding::Linear, ImageKind::Shadow),
              (Bytes{170, 170, 170}));
}

TEST(EightBit, DepthIsScaledByTheLargestT) {
    Image depth(4, 1, ImageKind::Depth);
    depth.at(0, 0) = glm::vec3(0.0f);  // no hit
    depth.at(1, 0) = glm::vec3(1.0f);  // 1/4 * 255 = 63.75
    depth.at(2, 0) = glm::vec3(2.0f);  // 2/4 * 255 = 127.5
    depth.at(3, 0) = glm::vec3(4.0f);  // the largest
    EXPECT_EQ(toEightBit(depth, Encoding::Srgb),
              (Bytes{0, 0, 0, 64, 64, 64, 128, 128, 128, 255, 255, 255}));
}

TEST(EightBit, DepthReadsTFromXOnly) {
    Image depth(2, 1, ImageKind::Depth);
    depth.at(0, 0) = glm::vec3(10.0f, 0.0f, 0.0f);
    depth.at(1, 0) = glm::vec3(5.0f, 0.0f, 0.0f);
    EXPECT_EQ(toEightBit(depth, Encoding::Linear), (Bytes{255, 255, 255, 128, 128, 128}));
}

TEST(EightBit, DepthWithNothingHitIsBlack) {
    EXPECT_EQ(toEightBit(Image(2, 1, ImageKind::Depth), Encoding::Linear), (Bytes(6, 0)));
}

TEST(EightBit, PrimitiveNoHitIsBlack) {
    EXPECT_EQ(eightBit(glm::vec3(-1.0f), Encoding::Linear, ImageKind::Primitive), (Bytes{0, 0, 0}));
}

TEST(EightBit, PrimitiveColoursAreDistinctAndNeverBlack) {
    Image ids(1000, 1, ImageKind::Primitive);
    for (int i = 0; i < 1000; ++i) ids.at(i, 0) = glm::vec3(static_cast<float>(i));
    const Bytes bytes = toEightBit(ids, Encoding::Linear);
    std::set<std::uint32_t> colours;
    for (int i = 0; i < 1000; ++i) {
        const std::uint32_t rgb = std::uint32_t{bytes[3 * i]} << 16 |
                                  std::uint32_t{bytes[3 * i + 1]} << 8 | bytes[3 * i + 2];
        EXPECT_NE(rgb, 0u) << "index " << i;
        colours.insert(rgb);
    }
    EXPECT_EQ(colours.size(), 1000u);
}

TEST(EightBit, PrimitiveColourDependsOnTheIndexOnly) {
    Image ids(2, 1, ImageKind::Primitive);
    ids.at(0, 0) = glm::vec3(7.0f);
    ids.at(1, 0) = glm::vec3(7.0f, -1.0f, -1.0f);  // only x holds the index
    const Bytes bytes = toEightBit(ids, Encoding::Linear);
    EXPECT_EQ(Bytes(bytes.begin(), bytes.begin() + 3), Bytes(bytes.begin() + 3, bytes.end()));
}

// ---- Writers (cli.md: .png .ppm .pfm) ----------------------------------------------------

class WriteImage : public ::testing::Test {
protected:
    void SetUp() override {
        folder_ = fs::temp_directory_path() /
                  ("umbra_test_image_" + std::to_string(::getpid()) + "_" +
                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(folder_);
        fs::create_directories(folder_);
    }
    void TearDown() override { fs::remove_all(folder_); }

    // Everything in the folder, so a test can see that no temporary was left behind.
    std::vector<std::string> folderContents() const {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(folder_))
            names.push_back(entry.path().filename().string());
        return names;
    }

    fs::path folder_;
};

// The 2x1 image of the PPM and PNG tests: 1, 0, 0.5 | 0, 1, 0.25.
Image twoByOne() {
    Image image(2, 1);
    image.at(0, 0) = glm::vec3(1.0f, 0.0f, 0.5f);
    image.at(1, 0) = glm::vec3(0.0f, 1.0f, 0.25f);
    return image;
}

TEST(IsImageExtension, KnowsPngPpmPfmInAnyCase) {
    EXPECT_TRUE(isImageExtension("a.png"));
    EXPECT_TRUE(isImageExtension("dir/a.PPM"));
    EXPECT_TRUE(isImageExtension("a.Pfm"));
    EXPECT_FALSE(isImageExtension("a.jpg"));
    EXPECT_FALSE(isImageExtension("a.exr"));
    EXPECT_FALSE(isImageExtension("png"));
    EXPECT_FALSE(isImageExtension("a.png.txt"));
}

TEST_F(WriteImage, PpmIsBinaryP6WithExactBytes) {
    const fs::path file = folder_ / "out.ppm";
    writeImage(twoByOne(), file, Encoding::Linear);
    Bytes expected = asBytes("P6\n2 1\n255\n");
    expected.insert(expected.end(), {255, 0, 128, 0, 255, 64});
    EXPECT_EQ(readFile(file), expected);
    EXPECT_EQ(folderContents(), std::vector<std::string>{"out.ppm"});
}

TEST_F(WriteImage, PpmAppliesSrgbToColour) {
    const fs::path file = folder_ / "out.ppm";
    writeImage(solid(1, 1, glm::vec3(0.5f, 0.0f, 1.0f)), file, Encoding::Srgb);
    Bytes expected = asBytes("P6\n1 1\n255\n");
    expected.insert(expected.end(), {188, 0, 255});
    EXPECT_EQ(readFile(file), expected);
}

TEST_F(WriteImage, ExtensionIsCaseInsensitive) {
    const fs::path file = folder_ / "OUT.PPM";
    writeImage(twoByOne(), file, Encoding::Linear);
    EXPECT_EQ(readFile(file).size(), 11u + 6u);  // "P6\n2 1\n255\n" and two pixels
}

TEST_F(WriteImage, PfmIsLittleEndianFloatRowsFromTheBottom) {
    Image image(1, 2);
    image.at(0, 0) = glm::vec3(1.0f, 2.0f, 3.0f);  // top
    image.at(0, 1) = glm::vec3(4.0f, 5.0f, 0.5f);  // bottom
    const fs::path file = folder_ / "out.pfm";
    writeImage(image, file, Encoding::Srgb);  // PFM ignores the encoding

    const Bytes bytes = readFile(file);
    const std::string header = "PF\n1 2\n-1.0\n";
    ASSERT_EQ(bytes.size(), header.size() + 2 * 3 * 4);
    EXPECT_EQ(Bytes(bytes.begin(), bytes.begin() + header.size()), asBytes(header));
    // 4.0f is 0x40800000: little-endian puts the 0x40 last.
    EXPECT_EQ(Bytes(bytes.begin() + header.size(), bytes.begin() + header.size() + 4),
              (Bytes{0x00, 0x00, 0x80, 0x40}));
    const std::vector<float> expected{4.0f, 5.0f, 0.5f, 1.0f, 2.0f, 3.0f};
    for (std::size_t i = 0; i < expected.size(); ++i)
        EXPECT_EQ(littleEndianFloat(bytes, header.size() + 4 * i), expected[i]) << "float " << i;
}

// shading.md §5: the PFM holds the averaged tone-mapped values, which with tone map `none`
// run above 1; the writer clamps nothing, so whatever the backend averaged is what is read.
TEST_F(WriteImage, PfmKeepsColoursAboveOneAsTheyAre) {
    Image image(3, 1);
    image.at(0, 0) = glm::vec3(1.5f, 1000.0f, 1.0f);
    image.at(1, 0) = glm::vec3(0.0f, 3e38f, 0.999f);
    image.at(2, 0) = glm::vec3(-0.25f, std::numeric_limits<float>::infinity(),
                               std::numeric_limits<float>::quiet_NaN());
    writeImage(image, folder_ / "hdr.pfm", Encoding::Linear);

    const Bytes bytes = readFile(folder_ / "hdr.pfm");
    const std::size_t header = std::string("PF\n3 1\n-1.0\n").size();
    ASSERT_EQ(bytes.size(), header + 3 * 12);
    const std::vector<float> expected{
        1.5f, 1000.0f, 1.0f, 0.0f, 3e38f, 0.999f, -0.25f, std::numeric_limits<float>::infinity()};
    for (std::size_t i = 0; i < expected.size(); ++i)
        EXPECT_EQ(littleEndianFloat(bytes, header + 4 * i), expected[i]) << "float " << i;
    EXPECT_TRUE(std::isnan(littleEndianFloat(bytes, header + 4 * 8)));
}

// shading.md §5: an 8-bit image clamps to [0, 1] before encoding; NaN becomes 0.
TEST_F(WriteImage, EightBitFilesClampColoursFirst) {
    Image image(2, 1);
    image.at(0, 0) = glm::vec3(1.5f, -0.5f, 1000.0f);
    image.at(1, 0) = glm::vec3(std::numeric_limits<float>::quiet_NaN(),
                               std::numeric_limits<float>::infinity(), 0.5f);
    for (Encoding encoding : {Encoding::Linear, Encoding::Srgb}) {
        const std::uint8_t half = encoding == Encoding::Srgb ? 188 : 128;
        const Bytes pixels{255, 0, 255, 0, 255, half};
        writeImage(image, folder_ / "out.ppm", encoding);
        Bytes expected = asBytes("P6\n2 1\n255\n");
        expected.insert(expected.end(), pixels.begin(), pixels.end());
        EXPECT_EQ(readFile(folder_ / "out.ppm"), expected);

        writeImage(image, folder_ / "out.png", encoding);
        int width = 0, height = 0, channels = 0;
        stbi_uc* read = stbi_load((folder_ / "out.png").c_str(), &width, &height, &channels, 3);
        ASSERT_NE(read, nullptr) << stbi_failure_reason();
        EXPECT_EQ(Bytes(read, read + 6), pixels);
        stbi_image_free(read);
    }
}

TEST_F(WriteImage, PfmKeepsAovValuesAsTheyAre) {
    Image ids(2, 1, ImageKind::Primitive);
    ids.at(0, 0) = glm::vec3(-1.0f);  // no hit
    ids.at(1, 0) = glm::vec3(12345.0f);
    Image depth(1, 1, ImageKind::Depth);
    depth.at(0, 0) = glm::vec3(12.5f);

    writeImage(ids, folder_ / "ids.pfm", Encoding::Linear);
    writeImage(depth, folder_ / "depth.pfm", Encoding::Linear);

    const Bytes idBytes = readFile(folder_ / "ids.pfm");
    const std::size_t idHeader = std::string("PF\n2 1\n-1.0\n").size();
    ASSERT_EQ(idBytes.size(), idHeader + 24);
    EXPECT_EQ(littleEndianFloat(idBytes, idHeader), -1.0f);
    EXPECT_EQ(littleEndianFloat(idBytes, idHeader + 12), 12345.0f);

    const Bytes depthBytes = readFile(folder_ / "depth.pfm");
    const std::size_t depthHeader = std::string("PF\n1 1\n-1.0\n").size();
    ASSERT_EQ(depthBytes.size(), depthHeader + 12);
    EXPECT_EQ(littleEndianFloat(depthBytes, depthHeader), 12.5f);
}

TEST_F(WriteImage, PngReadsBackWithExactPixels) {
    const fs::path file = folder_ / "out.png";
    writeImage(twoByOne(), file, Encoding::Linear);

    int width = 0, height = 0, channels = 0;
    stbi_uc* pixels = stbi_load(file.c_str(), &width, &height, &channels, 0);
    ASSERT_NE(pixels, nullptr) << stbi_failure_reason();
    const Bytes read(pixels, pixels + width * height * channels);
    stbi_image_free(pixels);
    EXPECT_EQ(width, 2);
    EXPECT_EQ(height, 1);
    EXPECT_EQ(channels, 3);
    EXPECT_EQ(read, (Bytes{255, 0, 128, 0, 255, 64}));
    EXPECT_EQ(folderContents(), std::vector<std::string>{"out.png"});
}

TEST_F(WriteImage, PngKeepsRowOrderAndAppliesSrgb) {
    Image image(1, 2);
    image.at(0, 0) = glm::vec3(0.5f, 0.0f, 0.0f);  // top: sRGB 188
    image.at(0, 1) = glm::vec3(0.0f, 0.0f, 1.0f);
    const fs::path file = folder_ / "out.png";
    writeImage(image, file, Encoding::Srgb);

    int width = 0, height = 0, channels = 0;
    stbi_uc* pixels = stbi_load(file.c_str(), &width, &height, &channels, 3);
    ASSERT_NE(pixels, nullptr) << stbi_failure_reason();
    const Bytes read(pixels, pixels + 6);
    stbi_image_free(pixels);
    EXPECT_EQ(read, (Bytes{188, 0, 0, 0, 0, 255}));
}

// Every byte of a larger image, whose rows the encoder filters and compresses, read back by
// another decoder (stb_image).
TEST_F(WriteImage, PngOfManyRowsReadsBackExactly) {
    Image image(257, 61);
    Bytes expected;
    std::uint32_t state = 12345u;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            glm::vec3 colour;
            for (int c = 0; c < 3; ++c) {
                state = state * 1664525u + 1013904223u;
                const int byte = static_cast<int>(state >> 24);
                colour[c] = static_cast<float>(byte) / 255.0f;
                expected.push_back(static_cast<std::uint8_t>(byte));
            }
            image.at(x, y) = colour;
        }
    }
    const fs::path file = folder_ / "many.png";
    writeImage(image, file, Encoding::Linear);

    int width = 0, height = 0, channels = 0;
    stbi_uc* pixels = stbi_load(file.c_str(), &width, &height, &channels, 3);
    ASSERT_NE(pixels, nullptr) << stbi_failure_reason();
    const Bytes read(pixels, pixels + std::size_t{257} * 61 * 3);
    stbi_image_free(pixels);
    EXPECT_EQ(width, 257);
    EXPECT_EQ(height, 61);
    EXPECT_EQ(read, expected);
}

// libpng refuses an image wider than its limit of 10^6 pixels: one line, and no file.
TEST_F(WriteImage, PngThatTheEncoderRefusesThrowsAndLeavesNothing) {
    const fs::path file = folder_ / "wide.png";
    try {
        writeImage(solid(1000001, 1, glm::vec3(0.5f)), file, Encoding::Linear);
        FAIL() << "no InputError";
    } catch (const InputError& error) {
        EXPECT_TRUE(std::string(error.what())
                        .starts_with("cannot write " + file.string() + ": PNG encoding failed: "))
            << error.what();
    }
    EXPECT_TRUE(folderContents().empty());
}

TEST_F(WriteImage, ReplacesAnExistingFile) {
    const fs::path file = folder_ / "out.ppm";
    std::ofstream(file) << "an older, longer file that must go entirely";
    writeImage(solid(1, 1, glm::vec3(0.0f)), file, Encoding::Linear);
    EXPECT_EQ(readFile(file), asBytes(std::string("P6\n1 1\n255\n") + std::string(3, '\0')));
    EXPECT_EQ(folderContents(), std::vector<std::string>{"out.ppm"});
}

TEST_F(WriteImage, MissingFolderThrowsAndLeavesNothing) {
    const fs::path file = folder_ / "missing" / "out.png";
    try {
        writeImage(twoByOne(), file, Encoding::Linear);
        FAIL() << "no InputError";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()),
                  "cannot write " + file.string() + ": No such file or directory");
    }
    EXPECT_FALSE(fs::exists(folder_ / "missing"));
    EXPECT_TRUE(folderContents().empty());
}

TEST_F(WriteImage, TargetThatIsAFolderThrowsAndRemovesTheTemporary) {
    // The temporary is written, the rename fails: it must not stay behind.
    const fs::path file = folder_ / "taken.ppm";
    fs::create_directory(file);
    EXPECT_THROW(writeImage(twoByOne(), file, Encoding::Linear), InputError);
    EXPECT_EQ(folderContents(), std::vector<std::string>{"taken.ppm"});
    EXPECT_TRUE(fs::is_directory(file));
}

TEST_F(WriteImage, UnknownExtensionThrowsNamingTheFormats) {
    const fs::path file = folder_ / "out.jpg";
    try {
        writeImage(twoByOne(), file, Encoding::Linear);
        FAIL() << "no InputError";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()),
                  file.string() + ": unknown image format \".jpg\" (use .png, .ppm or .pfm)");
    }
    EXPECT_TRUE(folderContents().empty());
}

TEST_F(WriteImage, EmptyImageThrows) {
    EXPECT_THROW(writeImage(Image(), folder_ / "out.png", Encoding::Linear), InputError);
    EXPECT_THROW(writeImage(Image(0, 5), folder_ / "out.pfm", Encoding::Linear), InputError);
    EXPECT_TRUE(folderContents().empty());
}

// ---- shading.md §6: agreement ------------------------------------------------------------

// 40 x 25 = 1000 pixels of mid grey (128 levels), so 0.1% is exactly one pixel.
Image thousandGrey() {
    return solid(40, 25, glm::vec3(levels(128)));
}

TEST(Agreement, IdenticalImagesAgreeWithInfinitePsnr) {
    const Agreement result = compareImages(thousandGrey(), thousandGrey());
    EXPECT_EQ(result.pixels, 1000u);
    EXPECT_EQ(result.pixelsOverTwo, 0u);
    EXPECT_EQ(result.shareOverTwo, 0.0);
    EXPECT_EQ(result.largestDifference, 0);
    EXPECT_EQ(result.meanAbsoluteDifferenceOfOthers, 0.0);
    EXPECT_EQ(result.psnr, std::numeric_limits<double>::infinity());
    EXPECT_TRUE(result.agree);
}

TEST(Agreement, OnePixelInAThousandOffByThreeStillAgrees) {
    Image b = thousandGrey();
    b.at(7, 3).y = levels(131);
    const Agreement result = compareImages(thousandGrey(), b);
    EXPECT_EQ(result.pixelsOverTwo, 1u);
    EXPECT_DOUBLE_EQ(result.shareOverTwo, 0.001);
    EXPECT_EQ(result.largestDifference, 3);
    EXPECT_EQ(result.meanAbsoluteDifferenceOfOthers, 0.0);  // the other 999 pixels are equal
    // PSNR is over every pixel: MSE = 9 / 3000; 10 log10(255^2 / 0.003) = 73.3596 dB.
    EXPECT_NEAR(result.psnr, 73.3596, 1e-4);
    EXPECT_TRUE(result.agree);
}

TEST(Agreement, TwoPixelsInAThousandOverTwoLevelsDisagree) {
    Image b = thousandGrey();
    b.at(0, 0).x = levels(131);
    b.at(39, 24).z = levels(100);
    const Agreement result = compareImages(thousandGrey(), b);
    EXPECT_EQ(result.pixelsOverTwo, 2u);
    EXPECT_DOUBLE_EQ(result.shareOverTwo, 0.002);
    EXPECT_EQ(result.largestDifference, 28);
    EXPECT_EQ(result.meanAbsoluteDifferenceOfOthers, 0.0);  // disagree on the share alone
    EXPECT_FALSE(result.agree);
}

TEST(Agreement, TwoLevelsIsNotOverTwo) {
    Image b = thousandGrey();
    for (int x = 0; x < 10; ++x) b.at(x, 0) = glm::vec3(levels(130));
    const Agreement result = compareImages(thousandGrey(), b);
    EXPECT_EQ(result.pixelsOverTwo, 0u);
    EXPECT_EQ(result.largestDifference, 2);
    EXPECT_DOUBLE_EQ(result.meanAbsoluteDifferenceOfOthers, 60.0 / 3000.0);  // 0.02
    EXPECT_TRUE(result.agree);
}

TEST(Agreement, EveryPixelOffByOneInOneChannelDisagreesOnTheMean) {
    Image b = thousandGrey();
    for (glm::vec3& p : b.pixels) p.x = levels(129);
    const Agreement result = compareImages(thousandGrey(), b);
    EXPECT_EQ(result.pixelsOverTwo, 0u);
    EXPECT_EQ(result.largestDifference, 1);
    EXPECT_DOUBLE_EQ(result.meanAbsoluteDifferenceOfOthers, 1.0 / 3.0);
    EXPECT_NEAR(result.psnr, 10.0 * std::log10(65025.0 * 3.0), 1e-9);  // MSE 1/3: 52.90 dB
    EXPECT_FALSE(result.agree);
}

TEST(Agreement, MeanMustBeBelowFiveHundredthsOfALevel) {
    // 149 levels over 3000 channels = 0.04967 agrees; 150 = 0.05 exactly does not.
    Image b = thousandGrey();
    for (int i = 0; i < 149; ++i) b.pixels[static_cast<std::size_t>(i)].x = levels(129);
    EXPECT_TRUE(compareImages(thousandGrey(), b).agree);
    b.pixels[149].x = levels(129);
    const Agreement result = compareImages(thousandGrey(), b);
    EXPECT_DOUBLE_EQ(result.meanAbsoluteDifferenceOfOthers, 0.05);
    EXPECT_FALSE(result.agree);
}

// shading.md §6 (v2): the mean is over the pixels not over 2 levels. One pixel far off (the
// 0.1% allowed: white, 127 levels above the grey in each channel) and the rest equal agree;
// over all pixels the mean would be 381 / 3000 = 0.127 levels, and they would not.
TEST(Agreement, PixelsOverTwoLevelsAreLeftOutOfTheMean) {
    Image b = thousandGrey();
    b.at(20, 10) = glm::vec3(1.0f);
    const Agreement result = compareImages(thousandGrey(), b);
    EXPECT_EQ(result.pixelsOverTwo, 1u);
    EXPECT_EQ(result.largestDifference, 127);
    EXPECT_EQ(result.meanAbsoluteDifferenceOfOthers, 0.0);
    EXPECT_TRUE(result.agree);
}

TEST(Agreement, MeanIsOverAllChannelsOfThePixelsWithinTwoLevels) {
    // One pixel 100 levels off in red (over 2), and 60 of the other 999 pixels 1 level off in
    // green: 60 levels over 3 * 999 channels = 0.02002, below 0.05 (over all pixels it would
    // be 160 / 3000 = 0.0533, not below).
    Image b = thousandGrey();
    b.pixels[0].x = levels(28);
    for (std::size_t i = 1; i <= 60; ++i) b.pixels[i].y = levels(129);
    const Agreement result = compareImages(thousandGrey(), b);
    EXPECT_EQ(result.pixelsOverTwo, 1u);
    EXPECT_DOUBLE_EQ(result.meanAbsoluteDifferenceOfOthers, 60.0 / (3.0 * 999.0));
    EXPECT_TRUE(result.agree);
    // One more pixel 1 level off in all three channels: 63 / 2997 = 0.02102, still agrees;
    // 90 more single levels in blue reach 153 / 2997 = 0.05105, and disagree on the mean.
    b.pixels[61] = glm::vec3(levels(129));
    EXPECT_DOUBLE_EQ(compareImages(thousandGrey(), b).meanAbsoluteDifferenceOfOthers,
                     63.0 / 2997.0);
    for (std::size_t i = 100; i < 190; ++i) b.pixels[i].z = levels(127);
    const Agreement more = compareImages(thousandGrey(), b);
    EXPECT_EQ(more.pixelsOverTwo, 1u);
    EXPECT_DOUBLE_EQ(more.meanAbsoluteDifferenceOfOthers, 153.0 / 2997.0);
    EXPECT_FALSE(more.agree);
}

TEST(Agreement, WhenEveryPixelIsOverTwoLevelsTheMeanOfNoPixelsIsZero) {
    Image b = thousandGrey();
    for (glm::vec3& p : b.pixels) p.z = levels(131);
    const Agreement result = compareImages(thousandGrey(), b);
    EXPECT_EQ(result.pixelsOverTwo, 1000u);
    EXPECT_EQ(result.shareOverTwo, 1.0);
    EXPECT_EQ(result.meanAbsoluteDifferenceOfOthers, 0.0);
    EXPECT_FALSE(result.agree);  // on the share
    const Agreement one = compareImages(solid(1, 1, glm::vec3(0.0f)), solid(1, 1, glm::vec3(1.0f)));
    EXPECT_EQ(one.pixelsOverTwo, 1u);
    EXPECT_EQ(one.meanAbsoluteDifferenceOfOthers, 0.0);
    EXPECT_FALSE(one.agree);
}

// umbra compare --max-over / --max-mad: a named bound, compared as §6's own.
TEST(Agreement, ANamedBoundIsComparedAsTheSpecsOwn) {
    Image b = thousandGrey();
    b.at(0, 0).x = levels(131);                                  // 2 pixels over 2 levels: 0.2%
    b.at(1, 0).x = levels(131);
    for (std::size_t i = 10; i < 40; ++i) b.pixels[i].y = levels(129);  // 30 / 2994 = 0.01002
    EXPECT_FALSE(compareImages(thousandGrey(), b).agree);      // over §6's 0.1%
    EXPECT_TRUE(compareImages(thousandGrey(), b, {0.002, 0.05}).agree);  // at most 0.2%: passes
    EXPECT_FALSE(compareImages(thousandGrey(), b, {0.0019, 0.05}).agree);
    EXPECT_FALSE(compareImages(thousandGrey(), b, {0.002, 30.0 / 2994.0}).agree);  // not below
    EXPECT_TRUE(compareImages(thousandGrey(), b, {0.002, 0.0101}).agree);
    EXPECT_FALSE(compareImages(thousandGrey(), thousandGrey(), {0.0, 0.0}).agree);  // nothing is below 0
}

// 3 in 3000 is exactly §6's 0.1%, though 0.001 * 3000 is not exactly 3 in doubles.
TEST(Agreement, ExactlyTheShareAgreesAtAnySize) {
    const Image a = solid(60, 50, glm::vec3(levels(128)));
    Image b = a;
    for (int x = 0; x < 3; ++x) b.at(x, 0).x = levels(140);
    EXPECT_TRUE(compareImages(a, b).agree);
    b.at(3, 0).x = levels(140);
    EXPECT_FALSE(compareImages(a, b).agree);
}

TEST(Agreement, ComparesTheLinearEightBitValues) {
    // Both round to 128 linear (127.5 and 127.6): equal, though the floats differ.
    const Agreement result =
        compareImages(solid(1, 1, glm::vec3(0.5f)), solid(1, 1, glm::vec3(127.6f / 255.0f)));
    EXPECT_EQ(result.largestDifference, 0);
    EXPECT_TRUE(result.agree);
}

TEST(Agreement, DifferentSizesOrKindsThrow) {
    EXPECT_THROW(compareImages(Image(2, 3), Image(3, 2)), InputError);
    EXPECT_THROW(compareImages(Image(2, 2), Image(2, 2, ImageKind::Depth)), InputError);
    EXPECT_THROW(differenceHeatMap(Image(2, 3), Image(3, 2)), InputError);
    EXPECT_THROW(compareImages(Image(), Image()), InputError);
}

TEST(HeatMap, RampsFromBlackThroughBlueAndRedToWhite) {
    // Differences of 0, 1, 2, 3, 17 and 40 levels in one channel of each pixel.
    Image a = solid(6, 1, glm::vec3(levels(100)));
    Image b = a;
    const int differences[] = {0, 1, 2, 3, 17, 40};
    for (int x = 0; x < 6; ++x) b.at(x, 0).z = levels(100 + differences[x]);
    const Image map = differenceHeatMap(a, b);
    EXPECT_EQ(map.width, 6);
    EXPECT_EQ(map.height, 1);
    EXPECT_EQ(map.kind, ImageKind::Color);
    EXPECT_EQ(map.at(0, 0), glm::vec3(0.0f));                       // equal: black
    EXPECT_EQ(map.at(1, 0), glm::vec3(0.0f, 0.0f, 0.4f));           // 1: dark blue
    EXPECT_EQ(map.at(2, 0), glm::vec3(0.0f, 0.4f, 1.0f));           // 2: blue
    EXPECT_EQ(map.at(3, 0), glm::vec3(1.0f, 0.0f, 0.0f));           // 3, over §6's 2: red
    EXPECT_EQ(map.at(4, 0), glm::vec3(1.0f, 28.0f / 29.0f, 0.0f));  // 17: near yellow
    EXPECT_EQ(map.at(5, 0), glm::vec3(1.0f));                       // >= 32: white
}

TEST(HeatMap, UsesTheLargestChannelDifference) {
    Image a = solid(1, 1, glm::vec3(levels(50)));
    Image b = solid(1, 1, glm::vec3(levels(51), levels(53), levels(48)));  // 1, 3, 2
    EXPECT_EQ(differenceHeatMap(a, b).at(0, 0), glm::vec3(1.0f, 0.0f, 0.0f));
}

}  // namespace
}  // namespace umbra
