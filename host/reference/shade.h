#pragma once
// Mirrors shaders/shade.glsl: shading.md §3 (lighting) and §4 (shadows).
#include "reference/intersect.h"

namespace umbra::reference {

// att_i of shading.md §3 for a point or spot light at distance d.
float attenuation(const Light& light, float d);

// spot_i of shading.md §3; L points from the surface to the light.
float spotFactor(const Light& light, vec3 L);

// The lit colour of a surface seen along `ray` (not yet clamped). `visibleLights` is set
// to the number of lights that reach the surface (dStr > 0 and not in shadow).
vec3 shade(const PackedScene& scene, const Ray& ray, const Surface& surface,
           int& visibleLights);

}  // namespace umbra::reference
