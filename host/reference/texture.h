#pragma once
// Mirrors shaders/texture.glsl: shading.md §3a (texture filtering).
#include <cstdint>

#include "reference/glsl.h"

namespace umbra {
struct PackedScene;
}

namespace umbra::reference {

// Whether a material's texture slot holds a texture (`feature`: its kScene*Textures bit).
bool hasTexture(int index, int feature);

// u by the wrap mode: in [0, 1] (clamp, repeat) or one mirrored period [0, 2] (mirror).
float wrapCoordinate(float u, int mode);

// A texel index at most one step outside [0, size), folded into it by the wrap mode.
int wrapIndex(int i, int size, int mode);

// The linear value of an 8-bit sRGB code, from the scene's table.
float decodeSrgb(const PackedScene& scene, std::uint32_t code);

// Texel (i, j) of a texture, decoded to linear RGB and alpha as `texels` says (kTexelsSrgb for
// colour textures, kTexelsLinear for data).
vec4 fetchTexel(const PackedScene& scene, const Texture& map, int i, int j, int texels);

// The uv that a texture reads from a surface's texture coordinates (xy = set 0, zw = set 1).
vec2 transformTexcoords(const Texture& map, vec4 texcoords);

// The filtered linear colour and alpha of texture `index` at a surface's texture coordinates;
// `texels` is how the slot that samples it decodes (kTexelsSrgb or kTexelsLinear).
vec4 sampleTexture(const PackedScene& scene, int index, vec4 texcoords, int texels);

// The texture coordinates of set 0 or 1 (Surface::texcoords).
vec2 texcoordSet(vec4 texcoords, int set);

}  // namespace umbra::reference
