// Mirrors host/reference/texture.cpp
#ifndef UMBRA_TEXTURE_GLSL
#define UMBRA_TEXTURE_GLSL

#include "layout.h"

// Reads the scene through what raytrace.comp declares: `scene`, textureAt and texelAt.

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

// --- shading.md §3a: one texel, its colour decoded from 8-bit sRGB to linear by the shared
// table, its alpha linear ---
float decodeSrgb(uint code) { return scene.srgbToLinear[code >> 2u][code & 3u]; }

vec4 fetchTexel(Texture map, int i, int j) {
    uint texel = texelAt(map.image.z + j * map.image.x + i);
    return vec4(decodeSrgb(texel & 0xffu), decodeSrgb((texel >> 8u) & 0xffu),
                decodeSrgb((texel >> 16u) & 0xffu), float(texel >> 24u) / 255.0);
}

// --- shading.md §3a: bilinear filtering of linear texels, texel centres at (i + 0.5) / w,
// no mipmaps ---
precise vec4 sampleTexture(int index, vec2 uv) {
    Texture map = textureAt(index);
    int width = map.image.x;
    int height = map.image.y;
    precise float x = wrapCoordinate(uv.x, map.wrap.x) * float(width) - 0.5;
    precise float y = wrapCoordinate(uv.y, map.wrap.y) * float(height) - 0.5;
    precise float x0 = floor(x);
    precise float y0 = floor(y);
    precise float fx = x - x0;
    precise float fy = y - y0;
    int i0 = wrapIndex(int(x0), width, map.wrap.x);
    int i1 = wrapIndex(int(x0) + 1, width, map.wrap.x);
    int j0 = wrapIndex(int(y0), height, map.wrap.y);
    int j1 = wrapIndex(int(y0) + 1, height, map.wrap.y);
    precise vec4 top = fetchTexel(map, i0, j0) * (1.0 - fx) + fetchTexel(map, i1, j0) * fx;
    precise vec4 bottom = fetchTexel(map, i0, j1) * (1.0 - fx) + fetchTexel(map, i1, j1) * fx;
    return top * (1.0 - fy) + bottom * fy;
}

// The texture coordinates of set 0 or 1 at a surface.
vec2 texcoordSet(vec4 texcoords, int set) { return set == 0 ? texcoords.xy : texcoords.zw; }

#endif
