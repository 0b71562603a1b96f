// Mirrors shaders/raytrace.comp
#include "reference/raytrace.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "reference/bvh.h"
#include "reference/camera.h"
#include "reference/shade.h"

namespace umbra {
namespace reference {

// --- shading.md §2, §5 and cli.md --aov: one sample ---
vec3 traceSample(const PackedScene& scene, const Ray& ray, int aov) {
    Hit hit;
    if (!closestHit(scene, ray, 0.0f, hit)) {
        if (aov == gpu::kAovNone) return clamp(vec3(scene.uniforms.background), 0.0f, 1.0f);
        if (aov == gpu::kAovPrimitive) return vec3(float(gpu::kNoPrimitive));
        return vec3(0.0f);
    }
    if (aov == gpu::kAovDepth) return vec3(hit.t);
    if (aov == gpu::kAovPrimitive) return vec3(float(hit.primitive));

    const Surface surface = hitSurface(scene, ray, hit);
    if (aov == gpu::kAovNormal) return 0.5f * surface.normal + 0.5f;

    int visibleLights = 0;
    const vec3 lit = shade(scene, ray, surface, visibleLights);
    if (aov == gpu::kAovShadow) {
        const int lights = scene.uniforms.counts.w;
        return vec3(lights == 0 ? 0.0f : float(visibleLights) / float(lights));
    }
    return clamp(lit, 0.0f, 1.0f);
}

// --- shading.md §1 and §5: n x n samples, each clamped, then averaged ---
vec3 renderPixel(const PackedScene& scene, int x, int y, int aov) {
    const int n = scene.uniforms.image.z;
    if (aov != gpu::kAovNone) {
        // cli.md: debug outputs use the first sample only.
        const vec2 s = samplePosition(0, 0, n);
        return traceSample(scene, cameraRay(scene.uniforms, float(x) + s.x, float(y) + s.y), aov);
    }
    vec3 sum = vec3(0.0f);
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const vec2 s = samplePosition(i, j, n);
            sum =
                sum + traceSample(scene, cameraRay(scene.uniforms, float(x) + s.x, float(y) + s.y),
                                  gpu::kAovNone);
        }
    }
    return sum / float(n * n);
}

}  // namespace reference

ReferenceRenderer::ReferenceRenderer(unsigned threads)
    : threads_(threads != 0 ? threads : std::max(1u, std::thread::hardware_concurrency())) {}

std::string ReferenceRenderer::device() const {
    return "cpu reference, " + std::to_string(threads_) + (threads_ == 1 ? " thread" : " threads");
}

Image ReferenceRenderer::renderImage(const PackedScene& scene, const RenderSettings& settings,
                                     RenderStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    Image image(scene.width(), scene.height(), imageKindOf(settings.aov));
    const int aov = aovConstant(settings.aov);
    const unsigned threads = std::min<unsigned>(threads_, static_cast<unsigned>(image.height));

    // Rows are handed out one at a time; every pixel depends only on the scene, so the
    // order (and the thread count) cannot change the result.
    std::atomic<int> nextRow{0};
    std::atomic<std::uint64_t> rays{0};
    auto work = [&](bool reportProgress) {
        std::uint64_t threadRays = 0;  // summed once per thread, as the shader per workgroup
        for (int y = nextRow++; y < image.height; y = nextRow++) {
            for (int x = 0; x < image.width; ++x) {
                // raytrace.comp main(): raysCast starts at 0 in every invocation.
                reference::raysCast = 0;
                image.at(x, y) = reference::renderPixel(scene, x, y, aov);
                threadRays += reference::raysCast;
            }
            if (reportProgress && settings.progress) {
                settings.progress(std::min(1.0, double(nextRow.load()) / image.height));
            }
        }
        rays += threadRays;
    };
    {
        std::vector<std::jthread> pool;  // joined at the end of this block
        for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work, false);
        work(true);
    }
    stats.rays = rays.load();
    stats.shader = {std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                    Clock::Host};
    return image;
}

}  // namespace umbra
