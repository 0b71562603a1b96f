// Mirrors host/reference/texture.cpp
#ifndef UMBRA_TEXTURE_GLSL
#define UMBRA_TEXTURE_GLSL

#include "layout.h"

// Reads the scene through what raytrace.comp declares: sceneHas, textureAt and texelAt.

// Whether a material's texture slot (`index`) holds a texture; `feature` is the slot's
// kScene*Textures bit, so a scene without such textures leaves out their sampling.
bool hasTexture(int index, int feature) { return sceneHas(feature) && index != kNoTexture; }

// --- shading.md §3a: a coordinate on the texture's axis, by its wrap mode: in [0, 1]
// (clamp), in one mirrored period [0, 2] (mirror), in [0, 1] (repeat) ---
precise float wrapCoordinate(float u, int mode) {
    if (!(abs(u) <= kLargestTextureCoordinate)) u = 0.0;  // NaN or infinite (layout.h)
    if (mode == kWrapClamp) return clamp(u, 0.0, 1.0);
    if (mode == kWrapMirror) return u - 2.0 * floor(u * 0.5);
    return u - floor(u);
}

// A texel index next to a wrapped coordinate (one step outside at most), folded into
// [0, size) by the wrap mode.
int wrapIndex(int i, int size, int mode) {
    if (mode == kWrapClamp) return clamp(i, 0, size - 1);
    if (mode == kWrapMirror) {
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
float decodeSrgb(uint code) { return uintBitsToFloat(texelAt(int(code))); }

vec4 fetchTexel(Texture map, int i, int j, int texels) {
    uint texel = texelAt(map.image.z + j * map.image.x + i);
    uvec4 codes = uvec4(texel & 0xffu, (texel >> 8u) & 0xffu, (texel >> 16u) & 0xffu, texel >> 24u);
    if (texels == kTexelsLinear) return vec4(codes) / 255.0;
    return vec4(decodeSrgb(codes.x), decodeSrgb(codes.y), decodeSrgb(codes.z),
                float(codes.w) / 255.0);
}

// --- shading.md §3a: the texture coordinates a texture reads at a surface: its set (a
// coordinate that is not finite, or beyond ±1e30, reads as 0), then its transform ---
precise vec2 transformTexcoords(Texture map, vec4 texcoords) {
    precise vec2 uv = map.image.w == 0 ? texcoords.xy : texcoords.zw;
    if (!(abs(uv.x) <= kLargestTextureCoordinate)) uv.x = 0.0;
    if (!(abs(uv.y) <= kLargestTextureCoordinate)) uv.y = 0.0;
    return vec2(map.transformU.x * uv.x + map.transformU.y * uv.y + map.transformU.z,
                map.transformV.x * uv.x + map.transformV.y * uv.y + map.transformV.z);
}

// --- shading.md §3a: texture `index` at a surface, filtered bilinearly (texel centres at
// (i + 0.5) / w) or nearest, no mipmaps; `texels` is how its slot decodes (fetchTexel) ---
precise vec4 sampleTexture(int index, vec4 texcoords, int texels) {
    Texture map = textureAt(index);
    int width = map.image.x;
    int height = map.image.y;
    precise vec2 uv = transformTexcoords(map, texcoords);
    precise float u = wrapCoordinate(uv.x, map.sampling.x) * float(width);
    precise float v = wrapCoordinate(uv.y, map.sampling.y) * float(height);
    if (sceneHas(kSceneNearestFiltering) &&
        (!sceneHas(kSceneBilinearFiltering) || map.sampling.z == kFilterNearest)) {
        return fetchTexel(map, wrapIndex(int(floor(u)), width, map.sampling.x),
                          wrapIndex(int(floor(v)), height, map.sampling.y), texels);
    }
    precise float x = u - 0.5;
    precise float y = v - 0.5;
    precise float x0 = floor(x);
    precise float y0 = floor(y);
    precise float fx = x - x0;
    precise float fy = y - y0;
    int i0 = wrapIndex(int(x0), width, map.sampling.x);
    int i1 = wrapIndex(int(x0) + 1, width, map.sampling.x);
    int j0 = wrapIndex(int(y0), height, map.sampling.y);
    int j1 = wrapIndex(int(y0) + 1, height, map.sampling.y);
    precise vec4 top =
        fetchTexel(map, i0, j0, texels) * (1.0 - fx) + fetchTexel(map, i1, j0, texels) * fx;
    precise vec4 bottom =
        fetchTexel(map, i0, j1, texels) * (1.0 - fx) + fetchTexel(map, i1, j1, texels) * fx;
    return top * (1.0 - fy) + bottom * fy;
}

// The texture coordinates of set 0 or 1 at a surface.
vec2 texcoordSet(vec4 texcoords, int set) { return set == 0 ? texcoords.xy : texcoords.zw; }

#endif
