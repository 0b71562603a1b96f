#pragma once
// Mirrors shaders/raytrace.comp: one pixel's samples, clamping and debug outputs; and the
// CPU reference backend's entry point.
#include <cstdint>

#include "backend/backend.h"
#include "image/image.h"
#include "pack/pack.h"
#include "reference/glsl.h"
#include "reference/intersect.h"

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

// A ray of a sample's tree (shading.md §7), traced or waiting to be: its weight W and depth.
struct TreeRay {
    Ray ray;
    vec3 weight;
    int depth;
};

// w_r, w_t and the transmitted direction of a hit (shading.md §7 steps 1 and 2).
void splitWeights(const Ray& ray, const Surface& surface, const Material& material,
                  vec3& reflected, vec3& transmitted, vec3& transmittedDirection);

// Whether a ray of that weight is traced (its largest channel >= 1/256).
bool worthTracing(vec3 weight);

// The children of a hit in the order they are traced (shading.md §7 step 3); returns how
// many of `children` it filled.
int childRays(const PackedScene& scene, const TreeRay& parent, const Surface& surface,
              const Material& material, float alpha, TreeRay (&children)[3]);

// What one ray of a sample's tree adds to the sample (shading.md §7), and its hit's children;
// with `aov` other than gpu::kAovNone, the debug output of its hit and no children.
vec3 traceRay(const PackedScene& scene, const TreeRay& tree, int aov, TreeRay (&children)[3],
              int& count);

// shading.md §5: a gpu::kToneMap* curve applied to an exposed colour.
vec3 toneMap(vec3 c, int mode);

// One camera ray's sample: its ray tree's colour, exposed and tone-mapped (shading.md §5, §7);
// or the debug output `aov` (a gpu::kAov* constant other than kAovNone) of its hit.
vec3 traceSample(const PackedScene& scene, const Ray& cameraRay, int aov);

// Pixel (x, y): the mean of its n x n tone-mapped samples, or the first sample's debug output.
vec3 renderPixel(const PackedScene& scene, int x, int y, int aov);

}  // namespace reference
}  // namespace umbra
