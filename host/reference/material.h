#pragma once
// Mirrors shaders/material.glsl: a material's terms at a point (shading.md §3a, §3b, §8).
#include "reference/glsl.h"

namespace umbra {
struct PackedScene;
}

namespace umbra::reference {

// diffuse ⊗ Cv ⊗ the base colour texel; w is the coverage α before the alphaMode (§2a).
vec4 baseColor(const PackedScene& scene, const Material& material, vec4 texcoords, vec4 color);

// Whether the material is glTF's metallic-roughness one (§8).
bool isMetallicRoughness(const Material& material);

// A glTF material's metallic, roughness and transmission at a point (§3b, §8).
vec3 metallicRoughnessAt(const PackedScene& scene, const Material& material, vec4 texcoords);

// k_t of a glTF material from its base colour and metallicRoughnessAt (§8).
vec3 transmittedColor(vec3 base, vec3 metallicRoughness);

// The material's terms at a point, its textures and vertex colour applied: what shade and
// the ray tree read (§3, §4, §7).
Material materialAtSurface(const PackedScene& scene, const Material& material, vec4 texcoords,
                           vec4 color);

}  // namespace umbra::reference
