#pragma once
// Mirrors shaders/bvh.glsl: closest-hit and any-hit queries through the PackedScene's BVH
// (planes, which are unbounded, are tested one by one beside it).
#include <cstdint>

#include "reference/intersect.h"

namespace umbra::reference {

// The rays this thread has traced since it last set it to 0, for umbra bench (the private
// global of bvh.glsl, one per invocation there): each closestHit and each transmittance
// query is one, so the count is of rays actually cast.
extern thread_local std::uint32_t raysCast;

// The closest hit with t > tMin (shading.md §2, §2a): the same hit as closestHitBruteForce.
bool closestHit(const PackedScene& scene, const Ray& ray, float tMin, Hit& hit);

// The shadow transmittance T of the surfaces at t in (0, tMax) (shading.md §4): the same as
// transmittanceBruteForce; stops at the first opaque one.
vec3 transmittance(const PackedScene& scene, const Ray& ray, float tMax);

}  // namespace umbra::reference
