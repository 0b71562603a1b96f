#include "ray_trees.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "reference/bvh.h"
#include "reference/camera.h"
#include "reference/material.h"
#include "reference/raytrace.h"

namespace umbra::test {

namespace {

using reference::Hit;
using reference::Ray;
using reference::Surface;
using reference::TreeRay;

// How far a child's weight is from the threshold of shading.md §7 step 3, relative to it.
float distanceToThreshold(vec3 weight) {
    const float largest = std::max({weight.x, weight.y, weight.z});
    return std::abs(largest / gpu::kSmallestRayWeight - 1.0f);
}

// host/reference/raytrace.cpp traceSample, counting instead of shading, and past the budget.
void traceTree(const PackedScene& scene, const Ray& cameraRay, RayTreeExtremes& extremes) {
    TreeRay pending[gpu::kRayStackSize];
    pending[0] = TreeRay{cameraRay, vec3(1.0f), 0};
    int size = 1;
    int traced = 0;  // the camera ray, then the secondary rays
    for (; size > 0 && traced <= gpu::kSecondaryRayBudget + 1; ++traced) {
        const TreeRay tree = pending[--size];
        Hit hit;
        if (!reference::closestHit(scene, tree.ray, 0.0f, hit)) continue;
        const Surface surface = reference::hitSurface(scene, tree.ray, hit);
        const gpu::Material material = reference::materialAtSurface(
            scene, scene.materials[surface.material], surface.texcoords, surface.color);
        const float alpha = material.info.y == gpu::kAlphaBlend ? material.diffuse.w : 1.0f;

        // Every child that step 3 considers, traced or not.
        if ((material.info.z & gpu::kMaterialUnlit) == 0 && tree.depth < scene.uniforms.tracing.y) {
            vec3 reflected;
            vec3 transmitted;
            vec3 direction;
            reference::splitWeights(tree.ray, surface, material, reflected, transmitted, direction);
            for (const vec3 split : {reflected, transmitted}) {
                extremes.nearestWeightToThreshold =
                    std::min(extremes.nearestWeightToThreshold,
                             distanceToThreshold(tree.weight * (alpha * split)));
            }
        }
        if (alpha < 1.0f) {
            extremes.nearestWeightToThreshold =
                std::min(extremes.nearestWeightToThreshold,
                         distanceToThreshold(tree.weight * (1.0f - alpha)));
        }

        TreeRay children[3];
        const int count = reference::childRays(scene, tree, surface, material, alpha, children);
        for (int i = count - 1; i >= 0; --i) pending[size++] = children[i];
    }
    extremes.mostSecondaryRays = std::max(extremes.mostSecondaryRays, traced - 1);
}

}  // namespace

RayTreeExtremes rayTreeExtremes(const PackedScene& scene) {
    RayTreeExtremes extremes;
    const int n = scene.uniforms.image.z;
    for (int y = 0; y < scene.height(); ++y) {
        for (int x = 0; x < scene.width(); ++x) {
            for (int j = 0; j < n; ++j) {
                for (int i = 0; i < n; ++i) {
                    const vec2 s = reference::samplePosition(i, j, n);
                    traceTree(scene,
                              reference::cameraRay(scene.uniforms, float(x) + s.x, float(y) + s.y),
                              extremes);
                }
            }
        }
    }
    return extremes;
}

bool decidable(const RayTreeExtremes& extremes) {
    constexpr float kLeastRelativeDistance = 1e-4f;  // shading.md §6
    return extremes.mostSecondaryRays < gpu::kSecondaryRayBudget &&
           extremes.nearestWeightToThreshold > kLeastRelativeDistance;
}

}  // namespace umbra::test
