#pragma once
// Mirrors shaders/raytrace.comp: one pixel's samples, clamping and debug outputs; and the
// CPU reference backend's entry point.
#include <cstdint>

#include "backend/backend.h"
#include "image/image.h"
#include "pack/pack.h"
#include "reference/glsl.h"

namespace umbra {

// The CPU reference backend. Deterministic: the same pixels for any thread count. Its
// stats count the rays as the shader counts them (umbra bench); its shader time is the
// pixel loop's, on the host's wall clock.
class ReferenceRenderer final : public Backend {
public:
    explicit ReferenceRenderer(unsigned threads = 0);  // 0: every core

    std::string name() const override { return "cpu"; }
    std::string device() const override;  // "cpu reference, N threads"
    unsigned threads() const { return threads_; }

protected:
    Image renderImage(const PackedScene& scene, const RenderSettings& settings,
                      RenderStats& stats) override;

private:
    unsigned threads_;
};

namespace reference {

// One camera ray's value: the clamped colour (shading.md §5), or the debug output `aov`
// (a gpu::kAov* constant).
vec3 traceSample(const PackedScene& scene, const Ray& ray, int aov);

// Pixel (x, y): the mean of its n x n clamped samples, or the first sample's debug output.
vec3 renderPixel(const PackedScene& scene, int x, int y, int aov);

}  // namespace reference
}  // namespace umbra
