#include "image/agreement.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "base/errors.h"

namespace umbra {

namespace {

std::string sizeText(const Image& image) {
    return std::to_string(image.width) + "x" + std::to_string(image.height);
}

void checkComparable(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size())
        throw InputError("cannot compare images of different sizes (" + sizeText(a) + " and " +
                         sizeText(b) + ")");
    if (a.kind != b.kind) throw InputError("cannot compare images of different kinds");
    if (a.pixels.empty()) throw InputError("cannot compare empty images");
}

// shading.md §6: the comparison is on the 8-bit linear images.
struct EightBitPair {
    std::vector<std::uint8_t> a;
    std::vector<std::uint8_t> b;

    int difference(std::size_t byte) const { return std::abs(int{a[byte]} - int{b[byte]}); }

    int largestInPixel(std::size_t pixel) const {
        return std::max(
            {difference(3 * pixel), difference(3 * pixel + 1), difference(3 * pixel + 2)});
    }
};

EightBitPair eightBitPair(const Image& a, const Image& b) {
    checkComparable(a, b);
    return {toEightBit(a, Encoding::Linear), toEightBit(b, Encoding::Linear)};
}

// The heat map's ramp: 1 and 2 levels (within the §6 tolerance) in dim blues, anything over
// 2 levels jumps to red, so it stands out, then runs through yellow to white at 32 levels.
glm::vec3 heat(int levels) {
    if (levels <= 0) return glm::vec3(0.0f);
    if (levels == 1) return glm::vec3(0.0f, 0.0f, 0.4f);
    if (levels == 2) return glm::vec3(0.0f, 0.4f, 1.0f);
    constexpr int kFirst = 3;
    constexpr int kWhite = 32;
    const float s = static_cast<float>(std::min(levels, kWhite) - kFirst) / (kWhite - kFirst);
    if (s <= 0.5f) return glm::vec3(1.0f, 2.0f * s, 0.0f);  // red to yellow
    return glm::vec3(1.0f, 1.0f, 2.0f * s - 1.0f);          // yellow to white
}

}  // namespace

Agreement compareImages(const Image& a, const Image& b) {
    const EightBitPair bytes = eightBitPair(a, b);
    Agreement result;
    result.pixels = a.pixels.size();

    std::uint64_t sumAbsolute = 0;
    std::uint64_t sumSquared = 0;
    for (std::size_t byte = 0; byte < bytes.a.size(); ++byte) {
        const int d = bytes.difference(byte);
        sumAbsolute += static_cast<std::uint64_t>(d);
        sumSquared += static_cast<std::uint64_t>(d * d);
        result.largestDifference = std::max(result.largestDifference, d);
    }
    for (std::size_t pixel = 0; pixel < result.pixels; ++pixel)
        if (bytes.largestInPixel(pixel) > kAgreementLevels) ++result.pixelsOverTwo;

    const double channels = 3.0 * static_cast<double>(result.pixels);
    result.shareOverTwo =
        static_cast<double>(result.pixelsOverTwo) / static_cast<double>(result.pixels);
    result.meanAbsoluteDifference = static_cast<double>(sumAbsolute) / channels;
    const double meanSquared = static_cast<double>(sumSquared) / channels;
    result.psnr = sumSquared == 0 ? std::numeric_limits<double>::infinity()
                                  : 10.0 * std::log10(255.0 * 255.0 / meanSquared);

    // shading.md §6.
    result.agree = withinAgreementShare(result.pixelsOverTwo, result.pixels) &&
                   result.meanAbsoluteDifference < kAgreementMeanLevels;
    return result;
}

std::size_t primitiveMismatches(const Image& primitiveA, const Image& primitiveB) {
    checkComparable(primitiveA, primitiveB);
    std::size_t mismatches = 0;
    for (std::size_t pixel = 0; pixel < primitiveA.pixels.size(); ++pixel) {
        if (primitiveA.pixels[pixel].x != primitiveB.pixels[pixel].x) ++mismatches;
    }
    return mismatches;
}

DifferenceCauses classifyDifferences(const Image& colourA, const Image& colourB,
                                     const Image& primitiveA, const Image& primitiveB,
                                     const Image& shadowA, const Image& shadowB) {
    const EightBitPair bytes = eightBitPair(colourA, colourB);
    checkComparable(primitiveA, primitiveB);
    checkComparable(shadowA, shadowB);
    if (primitiveA.pixels.size() != colourA.pixels.size() ||
        shadowA.pixels.size() != colourA.pixels.size()) {
        throw InputError("cannot classify differences of images of different sizes");
    }
    DifferenceCauses causes;
    for (std::size_t pixel = 0; pixel < colourA.pixels.size(); ++pixel) {
        if (bytes.largestInPixel(pixel) == 0) continue;
        if (primitiveA.pixels[pixel].x != primitiveB.pixels[pixel].x) {
            ++causes.primitive;
        } else if (shadowA.pixels[pixel].x != shadowB.pixels[pixel].x) {
            ++causes.shadow;
        } else {
            ++causes.rounding;
        }
    }
    return causes;
}

Image differenceHeatMap(const Image& a, const Image& b) {
    const EightBitPair bytes = eightBitPair(a, b);
    Image map(a.width, a.height, ImageKind::Color);
    for (std::size_t pixel = 0; pixel < map.pixels.size(); ++pixel)
        map.pixels[pixel] = heat(bytes.largestInPixel(pixel));
    return map;
}

}  // namespace umbra
