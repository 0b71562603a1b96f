// Mirrors shaders/raytrace.comp
#include "reference/raytrace.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "base/interruption.h"
#include "reference/bvh.h"
#include "reference/camera.h"
#include "reference/material.h"
#include "reference/shade.h"

namespace umbra {
namespace reference {

// --- shading.md §7 steps 1 and 2: the weights w_r and w_t of a hit, and the direction of
// its transmitted ray ---
void splitWeights(const Ray& ray, const Surface& surface, const Material& material,
                  vec3& reflected, vec3& transmitted, vec3& transmittedDirection) {
    const vec3 D = ray.direction;
    const vec3 N = surface.normal;
    const float cosTheta = clamp(-dot(D, N), 0.0f, 1.0f);
    const vec3 kr = vec3(material.reflective);
    const vec3 kt = vec3(material.transmissive);
    const float f90 = material.reflective.w;
    const float ior = material.transmissive.w;
    const bool thin = (material.info.z & gpu::kMaterialThin) != 0;

    // Step 2's geometry, when the surface refracts: η, q and total internal reflection.
    const bool refracts = !thin && kt != vec3(0.0f);
    const float eta = surface.front ? 1.0f / ior : ior;
    const float q = 1.0f - eta * eta * (1.0f - cosTheta * cosTheta);
    const bool totalInternalReflection = refracts && q < 0.0f;

    vec3 wr = kr;
    vec3 wt = kt;
    if ((material.info.z & gpu::kMaterialFresnel) != 0) {
        // Schlick, with the cosine of the less dense side: F reaches f90 at the critical angle.
        const float c = refracts && eta > 1.0f && q >= 0.0f ? sqrt(q) : cosTheta;
        const float m = 1.0f - c;
        const float m2 = m * m;
        const vec3 F = totalInternalReflection ? vec3(f90) : kr + (f90 - kr) * (m2 * m2 * m);
        wr = F;
        wt = kt * (1.0f - F);
    }
    transmittedDirection = D;
    if (totalInternalReflection) {
        wr = wr + wt;
        wt = vec3(0.0f);
    } else if (refracts) {
        transmittedDirection = normalize(eta * D + (eta * cosTheta - sqrt(q)) * N);
    }
    reflected = wr;
    transmitted = wt;
}

// shading.md §7: a child is traced only if the largest channel of its weight is >= 1/256.
bool worthTracing(vec3 weight) {
    return max(weight.x, max(weight.y, weight.z)) >= gpu::kSmallestRayWeight;
}

// --- shading.md §7 step 3: the children of a hit (coverage `alpha`), in the order they are
// traced: reflection, transmission, blending ---
int childRays(const PackedScene& scene, const TreeRay& parent, const Surface& surface,
              const Material& material, float alpha, TreeRay (&children)[3]) {
    // The shader's sceneSpawnsRays (a specialization constant) is this uniform.
    if (scene.uniforms.tracing.w == 0) return 0;
    const vec3 D = parent.ray.direction;
    const vec3 N = surface.normal;
    const vec3 P = surface.position;
    const vec3 offset = surface.geometricNormal * rayOffset(scene, P);
    int count = 0;
    if ((material.info.z & gpu::kMaterialUnlit) == 0 && parent.depth < scene.uniforms.tracing.y) {
        vec3 reflected;
        vec3 transmitted;
        vec3 transmittedDirection;
        splitWeights(parent.ray, surface, material, reflected, transmitted, transmittedDirection);
        vec3 weight = parent.weight * (alpha * reflected);
        if (worthTracing(weight)) {
            children[count] = TreeRay{Ray{P + offset, normalize(D - 2.0f * dot(D, N) * N)}, weight,
                                      parent.depth + 1};
            count = count + 1;
        }
        weight = parent.weight * (alpha * transmitted);
        if (worthTracing(weight)) {
            children[count] =
                TreeRay{Ray{P - offset, transmittedDirection}, weight, parent.depth + 1};
            count = count + 1;
        }
    }
    if (alpha < 1.0f) {
        const vec3 weight = parent.weight * (1.0f - alpha);
        if (worthTracing(weight)) {
            children[count] = TreeRay{Ray{P - offset, D}, weight, parent.depth};
            count = count + 1;
        }
    }
    return count;
}

// --- shading.md §5: a sample's colour after exposure, by the scene's tone map ---
vec3 toneMap(vec3 c, int mode) {
    if (mode == gpu::kToneMapNone) return c;
    if (mode == gpu::kToneMapReinhard) return c / (1.0f + c);
    if (mode == gpu::kToneMapAces) {
        return clamp(c * (2.51f * c + 0.03f) / (c * (2.43f * c + 0.59f) + 0.14f), 0.0f, 1.0f);
    }
    if (mode == gpu::kToneMapPbrNeutral) {
        // Khronos PBR Neutral: 0.0576 = 0.24², 0.52 = 0.76 - 0.24.
        const float m = min(c.x, min(c.y, c.z));
        const float offset = m < 0.08f ? m - 6.25f * m * m : 0.04f;
        vec3 shifted = c - offset;
        const float peak = max(shifted.x, max(shifted.y, shifted.z));
        if (peak < 0.76f) return shifted;
        const float newPeak = 1.0f - 0.0576f / (peak - 0.52f);
        shifted = shifted * (newPeak / peak);
        const float s = 1.0f - 1.0f / (0.15f * (peak - newPeak) + 1.0f);
        return (1.0f - s) * shifted + s * vec3(newPeak);
    }
    return clamp(c, 0.0f, 1.0f);
}

// --- shading.md §7: what one ray of a tree adds to its sample, W ⊗ α lit at its hit (or
// W ⊗ the background), and its hit's children; or, for a debug output (cli.md --aov), that
// of the camera ray's hit and no children (read at the hit that shades, as the shader must) ---
vec3 traceRay(const PackedScene& scene, const TreeRay& tree, int aov, TreeRay (&children)[3],
              int& count) {
    count = 0;
    Hit hit;
    if (!closestHit(scene, tree.ray, 0.0f, hit)) {
        if (aov != gpu::kAovNone) {
            return vec3(aov == gpu::kAovPrimitive ? float(gpu::kNoPrimitive) : 0.0f);
        }
        return tree.weight * vec3(scene.uniforms.background);
    }
    if (aov == gpu::kAovDepth) return vec3(hit.t);
    if (aov == gpu::kAovPrimitive) return vec3(float(hit.primitive));
    const Surface surface = hitSurface(scene, tree.ray, hit);
    if (aov == gpu::kAovNormal) return 0.5f * surface.normal + 0.5f;
    const Material material = materialAtSurface(scene, scene.materials[surface.material],
                                                surface.texcoords, surface.color);
    const float alpha = material.info.y == gpu::kAlphaBlend ? material.diffuse.w : 1.0f;
    float shadow;
    const vec3 lit = shade(scene, tree.ray, surface, material, shadow);
    if (aov == gpu::kAovShadow) {
        const int lights = scene.uniforms.counts.w;
        return vec3(lights == 0 ? 0.0f : shadow / float(lights));
    }
    count = childRays(scene, tree, surface, material, alpha, children);
    return tree.weight * (alpha * lit);
}

// --- shading.md §7 and §5: one sample: the sum over its ray tree, traced depth first from
// an explicit stack, then exposed and tone-mapped; a debug output as it is ---
vec3 traceSample(const PackedScene& scene, const Ray& cameraRay, int aov) {
    TreeRay pending[gpu::kRayStackSize];
    pending[0] = TreeRay{cameraRay, vec3(1.0f), 0};
    int size = 1;
    vec3 color = vec3(0.0f);
    // The camera ray, then at most kSecondaryRayBudget secondary rays in depth-first order;
    // children are pushed last first, so that they are traced in their order.
    for (int traced = 0; traced <= gpu::kSecondaryRayBudget && size > 0; ++traced) {
        size = size - 1;
        TreeRay children[3];
        int count;
        color = color + traceRay(scene, pending[size], aov, children, count);
        for (int i = count - 1; i >= 0; --i) {
            pending[size] = children[i];
            size = size + 1;
        }
    }
    if (aov != gpu::kAovNone) return color;
    return toneMap(color * scene.uniforms.exposure.x, scene.uniforms.tracing.x);
}

// --- shading.md §1 and §5: n x n samples, each tone-mapped, then averaged; a debug output
// from the first sample only (cli.md) ---
vec3 renderPixel(const PackedScene& scene, int x, int y, int aov) {
    const int n = scene.uniforms.image.z;
    const int taken = aov == gpu::kAovNone ? n : 1;
    vec3 sum = vec3(0.0f);
    for (int j = 0; j < taken; ++j) {
        for (int i = 0; i < taken; ++i) {
            const vec2 s = samplePosition(i, j, n);
            const Ray ray = cameraRay(scene.uniforms, float(x) + s.x, float(y) + s.y);
            sum = sum + traceSample(scene, ray, aov);
        }
    }
    return sum / float(taken * taken);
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
    const Region region = regionOf(scene, settings);
    Image image(region.width, region.height, imageKindOf(settings.aov));
    const int aov = aovConstant(settings.aov);
    const unsigned threads = std::min<unsigned>(threads_, static_cast<unsigned>(image.height));

    // Rows are handed out one at a time; every pixel depends only on the scene, so the
    // order (and the thread count) cannot change the result. Image pixel (x, y) is the full
    // image's pixel (region.x + x, region.y + y).
    std::atomic<int> nextRow{0};
    std::atomic<std::uint64_t> rays{0};
    auto work = [&](bool reportProgress) {
        std::uint64_t threadRays = 0;  // summed once per thread, as the shader per subgroup
        for (int y = nextRow++; y < image.height && !interruptRequested(); y = nextRow++) {
            for (int x = 0; x < image.width; ++x) {
                // raytrace.comp main(): raysCast starts at 0 in every invocation.
                reference::raysCast = 0;
                image.at(x, y) = reference::renderPixel(scene, region.x + x, region.y + y, aov);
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
    throwIfInterrupted();
    stats.rays = rays.load();
    stats.shader = {std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                    Clock::Host};
    return image;
}

}  // namespace umbra
