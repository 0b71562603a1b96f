#pragma once
// The agreement figures of shading.md §6, on the 8-bit linear images.
#include <cstddef>

#include "image/image.h"

namespace umbra {

// shading.md §6's thresholds, here alone: used by compareImages, `umbra compare`'s report
// and the parity tests. A pixel differs when some channel is more than kAgreementLevels
// apart; at most one pixel in kAgreementShareDenominator (0.1%) may differ, and the mean
// absolute difference over all channels of the other pixels must be below
// kAgreementMeanLevels.
inline constexpr int kAgreementLevels = 2;
inline constexpr std::size_t kAgreementShareDenominator = 1000;
inline constexpr double kAgreementSharePercent = 100.0 / kAgreementShareDenominator;
inline constexpr double kAgreementMeanLevels = 0.05;

// Whether `count` of `pixels` is within the 0.1%. Tested on the counts, so that exactly
// 0.1% passes without depending on how 0.001 rounds.
constexpr bool withinAgreementShare(std::size_t count, std::size_t pixels) {
    return count * kAgreementShareDenominator <= pixels;
}

// The bound the images are held to: shading.md §6's by default, or one a caller names (`umbra
// compare --max-over`, `--max-mad`), compared the same way: at most `maxShareOver` of the
// pixels over kAgreementLevels, and a mean absolute difference of the others below
// `meanBelow` levels.
struct AgreementBound {
    double maxShareOver = 1.0 / kAgreementShareDenominator;
    double meanBelow = kAgreementMeanLevels;
};

struct Agreement {
    std::size_t pixels = 0;         // pixels compared
    std::size_t pixelsOverTwo = 0;  // pixels with some channel more than kAgreementLevels apart
    double shareOverTwo = 0.0;      // pixelsOverTwo / pixels
    int largestDifference = 0;      // in levels, over all channels of all pixels
    // In levels, over all channels of the pixels not counted in pixelsOverTwo (shading.md
    // §6); 0 when every pixel is over.
    double meanAbsoluteDifferenceOfOthers = 0.0;
    double psnr = 0.0;   // dB, over all channels of all pixels; +infinity for identical images
    bool agree = false;  // within the bound's share and below its mean
};

// Compares two images of the same size and kind (throws InputError otherwise).
Agreement compareImages(const Image& a, const Image& b, const AgreementBound& bound = {});

// Where two colour images differ, from the same backends' primitive and shadow outputs:
// each pixel whose colour differs by any level is put down to the first cause that holds.
struct DifferenceCauses {
    std::size_t primitive = 0;  // a different primitive is seen (a silhouette or edge)
    std::size_t shadow = 0;     // same primitive, a different fraction of lights reaches it
    std::size_t rounding = 0;   // same primitive and shadow: floating-point rounding only
};

DifferenceCauses classifyDifferences(const Image& colourA, const Image& colourB,
                                     const Image& primitiveA, const Image& primitiveB,
                                     const Image& shadowA, const Image& shadowB);

// How many pixels see a different primitive id (the parity check of DESIGN.md).
std::size_t primitiveMismatches(const Image& primitiveA, const Image& primitiveB);

// A heat map of each pixel's largest channel difference in 8-bit levels: black where the
// images are equal, hotter colours for larger differences (for `compare --report`).
Image differenceHeatMap(const Image& a, const Image& b);

}  // namespace umbra
