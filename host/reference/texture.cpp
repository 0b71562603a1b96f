// Mirrors shaders/texture.glsl
#include "reference/texture.h"

#include <cassert>

#include "pack/pack.h"

namespace umbra::reference {

// Whether a material's texture slot (`index`) holds a texture. `feature`, the slot's
// kScene*Textures bit, is the shader's specialization; the reference branches for real.
bool hasTexture(int index, [[maybe_unused]] int feature) { return index != gpu::kNoTexture; }

// --- shading.md §3a: a coordinate on the texture's axis, by its wrap mode: in [0, 1]
// (clamp), in one mirrored period [0, 2] (mirror), in [0, 1] (repeat) ---
float wrapCoordinate(float u, int mode) {
    if (!(abs(u) <= gpu::kLargestTextureCoordinate)) u = 0.0f;  // NaN or infinite (layout.h)
    if (mode == gpu::kWrapClamp) return clamp(u, 0.0f, 1.0f);
    if (mode == gpu::kWrapMirror) return u - 2.0f * floor(u * 0.5f);
    return u - floor(u);
}

// A texel index next to a wrapped coordinate (one step outside at most), folded into
// [0, size) by the wrap mode.
int wrapIndex(int i, int size, int mode) {
    if (mode == gpu::kWrapClamp) return clamp(i, 0, size - 1);
    if (mode == gpu::kWrapMirror) {
        if (i < 0) i += 2 * size;
        if (i >= 2 * size) i -= 2 * size;
        return i < size ? i : 2 * size - 1 - i;
    }
    if (i < 0) i += size;
    if (i >= size) i -= size;
    return i;
}

// --- shading.md §3a: one texel, decoded to linear: a colour texture's RGB (`texels`
// kTexelsSrgb) from 8-bit sRGB by the shared table (layout.h kSrgbTableTexels), everything
// else as c / 255. `texels` is the constant of the call site that samples (its use's
// Texture.sampling.w), so that the shader's compiler leaves the table out of a data
// texture's sampling: lavapipe runs every path of an `if` ---
float decodeSrgb(const PackedScene& scene, std::uint32_t code) {
    return glm::uintBitsToFloat(scene.texels[code]);
}

vec4 fetchTexel(const PackedScene& scene, const Texture& map, int i, int j, int texels) {
    const std::uint32_t texel =
        scene.texels[static_cast<std::size_t>(map.image.z + j * map.image.x + i)];
    const uvec4 codes(texel & 0xffu, (texel >> 8u) & 0xffu, (texel >> 16u) & 0xffu,
                           texel >> 24u);
    if (texels == gpu::kTexelsLinear) return vec4(codes) / 255.0f;
    return vec4(decodeSrgb(scene, codes.x), decodeSrgb(scene, codes.y),
                decodeSrgb(scene, codes.z), float(codes.w) / 255.0f);
}

// --- shading.md §3a: the texture coordinates a texture reads at a surface: its set (a
// coordinate that is not finite, or beyond ±1e30, reads as 0), then its transform ---
vec2 transformTexcoords(const Texture& map, vec4 texcoords) {
    vec2 uv = map.image.w == 0 ? vec2(texcoords.x, texcoords.y) : vec2(texcoords.z, texcoords.w);
    if (!(abs(uv.x) <= gpu::kLargestTextureCoordinate)) uv.x = 0.0f;
    if (!(abs(uv.y) <= gpu::kLargestTextureCoordinate)) uv.y = 0.0f;
    return vec2(map.transformU.x * uv.x + map.transformU.y * uv.y + map.transformU.z,
                map.transformV.x * uv.x + map.transformV.y * uv.y + map.transformV.z);
}

// --- shading.md §3a: texture `index` at a surface, filtered bilinearly (texel centres at
// (i + 0.5) / w) or nearest, no mipmaps; `texels` is how its slot decodes (fetchTexel) ---
vec4 sampleTexture(const PackedScene& scene, int index, vec4 texcoords, int texels) {
    const Texture map = scene.textures[static_cast<std::size_t>(index)];
    // The call site's decoding is its slot's, as pack() recorded it (checked in debug builds:
    // the asan preset's tests).
    assert(texels == map.sampling.w);
    const int width = map.image.x;
    const int height = map.image.y;
    const vec2 uv = transformTexcoords(map, texcoords);
    const float u = wrapCoordinate(uv.x, map.sampling.x) * float(width);
    const float v = wrapCoordinate(uv.y, map.sampling.y) * float(height);
    if (map.sampling.z == gpu::kFilterNearest) {
        return fetchTexel(scene, map, wrapIndex(int(floor(u)), width, map.sampling.x),
                          wrapIndex(int(floor(v)), height, map.sampling.y), texels);
    }
    const float x = u - 0.5f;
    const float y = v - 0.5f;
    const float x0 = floor(x);
    const float y0 = floor(y);
    const float fx = x - x0;
    const float fy = y - y0;
    const int i0 = wrapIndex(int(x0), width, map.sampling.x);
    const int i1 = wrapIndex(int(x0) + 1, width, map.sampling.x);
    const int j0 = wrapIndex(int(y0), height, map.sampling.y);
    const int j1 = wrapIndex(int(y0) + 1, height, map.sampling.y);
    const vec4 top = fetchTexel(scene, map, i0, j0, texels) * (1.0f - fx) +
                     fetchTexel(scene, map, i1, j0, texels) * fx;
    const vec4 bottom = fetchTexel(scene, map, i0, j1, texels) * (1.0f - fx) +
                        fetchTexel(scene, map, i1, j1, texels) * fx;
    return top * (1.0f - fy) + bottom * fy;
}

// The texture coordinates of set 0 or 1 at a surface.
vec2 texcoordSet(vec4 texcoords, int set) {
    return set == 0 ? vec2(texcoords.x, texcoords.y) : vec2(texcoords.z, texcoords.w);
}

}  // namespace umbra::reference
