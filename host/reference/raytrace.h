#pragma once
// Mirrors shaders/raytrace.comp: one pixel's samples, clamping and debug outputs; and the
// CPU reference backend's entry point.
#include <cstdint>

#include "image/image.h"
#include "pack/pack.h"
#include "reference/glsl.h"
#include "render_settings.h"

namespace umbra {

// The image of shading.md. Deterministic: the same pixels for any thread count. With
// `raysCast`, also the number of rays traced (primary plus shadow rays, as the shader
// counts them: umbra bench).
Image renderReference(const PackedScene& scene, const RenderSettings& settings,
                      std::uint64_t* raysCast = nullptr);

namespace reference {

// One camera ray's value: the clamped colour (shading.md §5), or the debug output `aov`
// (a gpu::kAov* constant).
vec3 traceSample(const PackedScene& scene, const Ray& ray, int aov);

// Pixel (x, y): the mean of its n x n clamped samples, or the first sample's debug output.
vec3 renderPixel(const PackedScene& scene, int x, int y, int aov);

}  // namespace reference
}  // namespace umbra
