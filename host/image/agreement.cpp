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

Agreement compareImages(const Image& a, const Image& b, const AgreementBound& bound) {
    const EightBitPair bytes = eightBitPair(a, b);
    Agreement result;
    result.pixels = a.pixels.size();

    std::uint64_t sumAbsoluteOfOthers = 0;  // of the pixels not over kAgreementLevels
    std::uint64_t sumSquared = 0;
    for (std::size_t pixel = 0; pixel < result.pixels; ++pixel) {
        const bool over = bytes.largestInPixel(pixel) > kAgreementLevels;
        if (over) ++result.pixelsOverTwo;
        for (std::size_t byte = 3 * pixel; byte < 3 * pixel + 3; ++byte) {
            const int d = bytes.difference(byte);
            if (!over) sumAbsoluteOfOthers += static_cast<std::uint64_t>(d);
            sumSquared += static_cast<std::uint64_t>(d * d);
            result.largestDifference = std::max(result.largestDifference, d);
        }
    }

    result.shareOverTwo =
        static_cast<double>(result.pixelsOverTwo) / static_cast<double>(result.pixels);
    // shading.md §6: the mean is over all channels of the other pixels, so that the few
    // pixels an edge flips (the share's business) do not count twice. The spec leaves the
    // mean of no pixels open; it is 0 here, and such images disagree on the share anyway.
    const double otherChannels = 3.0 * static_cast<double>(result.pixels - result.pixelsOverTwo);
    result.meanAbsoluteDifferenceOfOthers =
        otherChannels == 0.0 ? 0.0 : static_cast<double>(sumAbsoluteOfOthers) / otherChannels;
    const double meanSquared =
        static_cast<double>(sumSquared) / (3.0 * static_cast<double>(result.pixels));
    result.psnr = sumSquared == 0 ? std::numeric_limits<double>::infinity()
                                  : 10.0 * std::log10(255.0 * 255.0 / meanSquared);

    // shading.md §6. The share is the division's correctly rounded result, as the bound is the
    // nearest double to its decimal, so that exactly the bound (0.1%: 1 in 1000) passes.
    result.agree = result.shareOverTwo <= bound.maxShareOver &&
                   result.meanAbsoluteDifferenceOfOthers < bound.meanBelow;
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
