#pragma once
// Mirrors shaders/shade.glsl: shading.md §3 (lighting) and §4 (shadows).
#include "reference/intersect.h"

namespace umbra::reference {

// o of shading.md §4: the offset of shadow and secondary rays from a hit point P.
float rayOffset(const PackedScene& scene, vec3 P);

// att_i of shading.md §3 for a point or spot light at distance d.
float attenuation(const Light& light, float d);

// spot_i of shading.md §3; L points from the surface to the light.
float spotFactor(const Light& light, vec3 L);

// The lit colour of a surface seen along `ray` (not clamped). `shadow` is set to the sum
// over the lights of the mean channel of their transmittance T_i (0 for a light behind).
vec3 shade(const PackedScene& scene, const Ray& ray, const Surface& surface,
           const Material& material, float& shadow);

}  // namespace umbra::reference
