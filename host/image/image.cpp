#include "image/image.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace umbra {

Image::Image(int width, int height, ImageKind kind) : width(width), height(height), kind(kind) {
    if (width < 0 || height < 0) throw std::invalid_argument("Image: negative size");
    pixels.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height),
                  glm::vec3(0.0f));
}

bool regionInside(const Region& region, int width, int height) {
    return region.x >= 0 && region.y >= 0 && region.width > 0 && region.height > 0 &&
           region.x < width && region.y < height && region.width <= width - region.x &&
           region.height <= height - region.y;
}

float encodeSrgb(float c) {
    // shading.md §5, in float as written there.
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

namespace {

// [0, 1]; NaN becomes 0 (the comparison fails), so no input can make a byte out of range.
float clamp01(float v) {
    return v > 0.0f ? std::min(v, 1.0f) : 0.0f;
}

// shading.md §5: round(255 * v), half away from zero, for v in [0, 1]. The min() guards a
// value a rounding step above 1 (encodeSrgb(1) may be 1 + 1 ulp).
std::uint8_t level(float v) {
    return static_cast<std::uint8_t>(std::min(std::lround(255.0f * v), 255L));
}

void appendRgb(std::vector<std::uint8_t>& bytes, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    bytes.push_back(r);
    bytes.push_back(g);
    bytes.push_back(b);
}

void appendColor(std::vector<std::uint8_t>& bytes, const Image& image, Encoding encoding) {
    // Clamp before encoding: encodeSrgb is defined on [0, 1] only.
    auto e = [encoding](float c) {
        const float clamped = clamp01(c);
        return encoding == Encoding::Srgb ? encodeSrgb(clamped) : clamped;
    };
    for (const glm::vec3& p : image.pixels)
        appendRgb(bytes, level(e(p.x)), level(e(p.y)), level(e(p.z)));
}

void appendUnitValues(std::vector<std::uint8_t>& bytes, const Image& image) {
    for (const glm::vec3& p : image.pixels)
        appendRgb(bytes, level(clamp01(p.x)), level(clamp01(p.y)), level(clamp01(p.z)));
}

// cli.md `--aov depth`: 8-bit images scale by the largest t. The value is read from x, so
// a backend may store t in x only or in all three channels. Infinite or NaN t do not set
// the scale, or they would turn every finite t black.
void appendDepth(std::vector<std::uint8_t>& bytes, const Image& image) {
    float largest = 0.0f;
    for (const glm::vec3& p : image.pixels)
        if (std::isfinite(p.x)) largest = std::max(largest, p.x);
    for (const glm::vec3& p : image.pixels) {
        const std::uint8_t gray = largest > 0.0f ? level(clamp01(p.x / largest)) : 0;
        appendRgb(bytes, gray, gray, gray);
    }
}

// A bijection on 24 bits (xor-shifts and odd multipliers modulo 2^24 are each invertible),
// so distinct inputs give distinct colours, and neighbouring indices land far apart.
std::uint32_t mix24(std::uint32_t x) {
    constexpr std::uint32_t kMask = 0xFFFFFFu;
    x ^= x >> 12;
    x = (x * 0x9E3779u) & kMask;
    x ^= x >> 11;
    x = (x * 0x85EBCBu) & kMask;
    x ^= x >> 12;
    return x;
}

// cli.md `--aov primitive`: a distinct colour per index, black for no hit. mix24 maps 0 to
// 0 only, so hashing index + 1 is never black. Every index up to 2^24 - 2 (all that a float
// holds exactly) gets its own colour; larger ones share the last.
void appendPrimitive(std::vector<std::uint8_t>& bytes, const Image& image) {
    constexpr float kLargestIndex = 16777214.0f;  // 2^24 - 2
    for (const glm::vec3& p : image.pixels) {
        if (!(p.x >= 0.0f)) {  // -1 (no hit), any negative, or NaN
            appendRgb(bytes, 0, 0, 0);
            continue;
        }
        const auto index = static_cast<std::uint32_t>(std::min(p.x, kLargestIndex));
        const std::uint32_t rgb = mix24(index + 1);
        appendRgb(bytes, static_cast<std::uint8_t>(rgb >> 16), static_cast<std::uint8_t>(rgb >> 8),
                  static_cast<std::uint8_t>(rgb));
    }
}

}  // namespace

std::vector<std::uint8_t> toEightBit(const Image& image, Encoding encoding) {
    std::vector<std::uint8_t> bytes;
    bytes.reserve(image.pixels.size() * 3);
    switch (image.kind) {
        case ImageKind::Color:
            appendColor(bytes, image, encoding);
            break;
        case ImageKind::Depth:
            appendDepth(bytes, image);
            break;
        case ImageKind::Normal:  // already 0.5 * N + 0.5
        case ImageKind::Shadow:  // a fraction
            appendUnitValues(bytes, image);
            break;
        case ImageKind::Primitive:
            appendPrimitive(bytes, image);
            break;
    }
    return bytes;
}

}  // namespace umbra
