#pragma once
// A float RGB image, row 0 at the top, and its 8-bit form (shading.md §5).
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "base/encoding.h"

namespace umbra {

// What the pixels mean, which decides how they become 8-bit (cli.md `--aov`).
enum class ImageKind {
    Color,      // clamped linear colour
    Depth,      // hit distance t in x, 0 where nothing is hit
    Normal,     // 0.5 * N + 0.5
    Primitive,  // the primitive index in x, -1 for no hit
    Shadow,     // fraction of lights visible
};

// A rectangle of an image's pixels (cli.md --region): (x, y) its first pixel, row 0 at the top.
struct Region {
    int x = 0;
    int y = 0;
    int width = 0;
    int height = 0;
    bool operator==(const Region&) const = default;
};

// Whether `region` has pixels and all of them lie in a width x height image. Compared without
// adding, so that no sum can overflow.
bool regionInside(const Region& region, int width, int height);

struct Image {
    int width = 0;
    int height = 0;
    ImageKind kind = ImageKind::Color;
    std::vector<glm::vec3> pixels;  // width * height, row by row from the top

    Image() = default;
    // Zero-filled. Throws std::invalid_argument for a negative size.
    Image(int width, int height, ImageKind kind = ImageKind::Color);

    glm::vec3& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
    const glm::vec3& at(int x, int y) const {
        return pixels[static_cast<std::size_t>(y) * width + x];
    }
};

// The sRGB transfer function of shading.md §5 for c in [0, 1], in float as written there.
float encodeSrgb(float c);

// The 8-bit RGB bytes, rows from the top; values are clamped to [0, 1] first (NaN to 0).
// Color: round(255 * e(c)) with e the encoding (shading.md §5). Depth: gray, t scaled by
// the largest finite t (all black when none is > 0). Normal, Shadow: round(255 * v).
// Primitive: a distinct colour per index, never black, and black for no hit (< 0).
// `encoding` applies to Color only.
std::vector<std::uint8_t> toEightBit(const Image& image, Encoding encoding);

}  // namespace umbra
