// Mirrors shaders/bvh.glsl
#include "reference/bvh.h"

#include "pack/pack.h"

namespace umbra::reference {

namespace {

using glm::floatBitsToInt;
using glm::intBitsToFloat;
using gpu::ChildFloats;

// A BVH primitive: a sphere id, or a triangle's (shaders/layout.h primitive ids). `tests`
// are its kSurface* bits.
bool intersectPrimitive(const PackedScene& scene, int primitive, const Ray& ray, float tMin,
                        float& t, vec2& barycentrics, int& tests) {
    const ivec4 counts = scene.uniforms.counts;
    if (isSphere(scene, primitive)) {
        const Sphere& sphere = scene.spheres[primitive];
        tests = sphere.info.y;
        return intersectSphere(sphere, ray, tMin, t);
    }
    const Triangle& triangle = scene.triangles[primitive - counts.x - counts.y];
    tests = triangle.info.w;
    return intersectTriangle(triangle, ray, tMin, t, barycentrics);
}

// Entry i of the BVH primitive list. The shader computes it in a scene without spheres (the
// triangles are stored in leaf order, so entry i is triangle i); the reference reads it.
int leafPrimitive(const PackedScene& scene, int i) {
    return scene.bvhPrimitives[i];
}

// --- The slab test of a node's child boxes, with precomputed inverse direction ---
// Where the ray enters each child's box, if it does within (tMin, tMax); else infinity. All
// four at once from the node's axis-by-axis bounds (shaders/layout.h BvhNode): a loop over
// the children that GCC turns into one 4-wide operation per line (glm::vec4's operations it
// leaves scalar). Always inlined: GCC at -O2 left the binary tree's boxEntry a call, a third
// of the time of a frame.
[[gnu::always_inline]] inline ChildFloats boxEntries(const gpu::BvhNode& node, vec3 origin,
                                                     vec3 inverseDirection, float tMin,
                                                     float tMax) {
    ChildFloats entries;
    for (int c = 0; c < gpu::kBvhWidth; ++c) {
        const float x0 = (node.lowerX[c] - origin.x) * inverseDirection.x;
        const float x1 = (node.upperX[c] - origin.x) * inverseDirection.x;
        const float y0 = (node.lowerY[c] - origin.y) * inverseDirection.y;
        const float y1 = (node.upperY[c] - origin.y) * inverseDirection.y;
        const float z0 = (node.lowerZ[c] - origin.z) * inverseDirection.z;
        const float z1 = (node.upperZ[c] - origin.z) * inverseDirection.z;
        const float enter = max(max(min(x0, x1), min(y0, y1)), max(min(z0, z1), tMin));
        const float exit = min(min(max(x0, x1), max(y0, y1)), min(max(z0, z1), tMax));
        entries[c] = enter <= exit * gpu::kBoxSlack ? enter : gpu::kInfinity;
    }
    return entries;
}

// 1 / direction, with components too small to invert replaced by ±kSmallestDirection (layout.h).
vec3 inverseOf(vec3 direction) {
    vec3 safe = direction;
    for (int axis = 0; axis < 3; ++axis) {
        if (abs(safe[axis]) < gpu::kSmallestDirection) {
            safe[axis] = safe[axis] < 0.0f ? -gpu::kSmallestDirection : gpu::kSmallestDirection;
        }
    }
    return vec3(1.0f) / safe;
}

// A traversal stack entry is a traversal reference (layout.h): an inner node's index (>= 0),
// or a leaf, negative: the complement of its first entry in the BVH primitive list, shifted
// by kBvhLeafCountBits, and its count.
int leafFirstOf(int reference) {
    return ~reference >> gpu::kBvhLeafCountBits;
}
int leafCountOf(int reference) {
    return ~reference & gpu::kBvhLeafCountMask;
}

// Children i and j in the order of their entries, nearer first.
[[gnu::always_inline]] inline void orderPair(ChildFloats& entries, ivec4& children, int i, int j) {
    const float entryI = entries[i];
    const float entryJ = entries[j];
    const int childI = children[i];
    const int childJ = children[j];
    const bool swapped = entryJ < entryI;
    entries[i] = swapped ? entryJ : entryI;
    entries[j] = swapped ? entryI : entryJ;
    children[i] = swapped ? childJ : childI;
    children[j] = swapped ? childI : childJ;
}

// A node's children in the order of their entries, nearest first, those the ray misses
// (entry infinity) last: a sorting network, the same five exchanges for every ray.
[[gnu::always_inline]] inline void nearestFirst(ChildFloats& entries, ivec4& children) {
    orderPair(entries, children, 0, 1);
    orderPair(entries, children, 2, 3);
    orderPair(entries, children, 0, 2);
    orderPair(entries, children, 1, 3);
    orderPair(entries, children, 1, 2);
}

}  // namespace

thread_local std::uint32_t raysCast = 0;

// --- shading.md §2, §2a: closest hit — planes one by one, then the BVH, nearest child first ---
bool closestHit(const PackedScene& scene, const Ray& ray, float tMin, Hit& hit) {
    raysCast = raysCast + 1;
    const ivec4 counts = scene.uniforms.counts;
    hit.t = gpu::kInfinity;
    hit.primitive = gpu::kNoPrimitive;
    float t = 0.0f;
    vec2 barycentrics(0.0f);
    int tests = 0;
    for (int i = 0; i < counts.y; ++i) {
        const Plane& plane = scene.planes[i];
        if (intersectPlane(plane, ray, tMin, t) && t < hit.t &&
            surfaceCounts(scene, counts.x + i, planeTests(plane.info.y), ray, barycentrics)) {
            hit.t = t;
            hit.primitive = counts.x + i;
        }
    }
    if (scene.uniforms.bvh.x == 0) return hit.primitive != gpu::kNoPrimitive;

    const vec3 inverseDirection = inverseOf(ray.direction);
    // What is still to visit (inner nodes, and leaves other than the nearest child), and the
    // bits of where the ray enters it: one array, because lavapipe stores to it lane by lane.
    // The root's box is never tested: its children's are.
    ivec2 stack[gpu::kBvhStackSize];
    stack[0] = ivec2(0, floatBitsToInt(tMin));
    int size = 1;
    while (size > 0) {
        size = size - 1;
        const ivec2 popped = stack[size];
        // A nearer hit was found since it was pushed.
        if (intBitsToFloat(popped.y) > hit.t) continue;
        const int reference = popped.x;
        // The leaf whose primitives this step tests: the popped one, or the nearest child.
        int leafFirst = 0;
        int leafCount = 0;
        if (reference < 0) {
            leafFirst = leafFirstOf(reference);
            leafCount = leafCountOf(reference);
        } else {
            const gpu::BvhNode& node = scene.bvhNodes[reference];
            ChildFloats childEntries = boxEntries(node, ray.origin, inverseDirection, tMin, hit.t);
            ivec4 children = node.children;
            nearestFirst(childEntries, children);
            // Popped last in, first out: the farthest pushed first, so the nearest child is
            // visited next; a nearest leaf at once. Every child is written to the top and kept
            // only if the ray enters it: no branch for lavapipe to predicate, and each write
            // lands where a kept child could (BvhStats::stackNeed). Unrolled here (the shader's
            // compiler unrolls it anyway), so that GCC keeps the entries in registers rather
            // than indexing them through memory: 1.03-1.07x on the CPU.
#pragma GCC unroll 4
            for (int c = gpu::kBvhWidth - 1; c > 0; --c) {
                stack[size] = ivec2(children[c], floatBitsToInt(childEntries[c]));
                size = size + (childEntries[c] < gpu::kInfinity ? 1 : 0);
            }
            const bool entersNearest = childEntries[0] < gpu::kInfinity;
            stack[size] = ivec2(children[0], floatBitsToInt(childEntries[0]));
            size = size + (entersNearest && children[0] >= 0 ? 1 : 0);
            if (entersNearest && children[0] < 0) {
                leafFirst = leafFirstOf(children[0]);
                leafCount = leafCountOf(children[0]);
            }
        }
        for (int i = leafFirst; i < leafFirst + leafCount; ++i) {
            const int primitive = leafPrimitive(scene, i);
            if (intersectPrimitive(scene, primitive, ray, tMin, t, barycentrics, tests) &&
                t < hit.t && surfaceCounts(scene, primitive, tests, ray, barycentrics)) {
                hit.t = t;
                hit.primitive = primitive;
                hit.barycentrics = barycentrics;
            }
        }
    }
    return hit.primitive != gpu::kNoPrimitive;
}

// --- shading.md §4: the product of τ over every surface in (0, tMax), a sphere at both
// roots; 0 at the first opaque one ---
vec3 transmittance(const PackedScene& scene, const Ray& ray, float tMax) {
    raysCast = raysCast + 1;
    const ivec4 counts = scene.uniforms.counts;
    vec3 through(1.0f);
    float t = 0.0f;
    vec2 barycentrics(0.0f);
    int tests = 0;
    for (int i = 0; i < counts.y; ++i) {
        const Plane& plane = scene.planes[i];
        if (intersectPlane(plane, ray, 0.0f, t) && t < tMax &&
            !shadowPasses(scene, through, counts.x + i, planeTests(plane.info.y), ray,
                          barycentrics)) {
            return vec3(0.0f);
        }
    }
    if (scene.uniforms.bvh.x == 0) return through;

    const vec3 inverseDirection = inverseOf(ray.direction);
    int stack[gpu::kBvhStackSize];
    stack[0] = 0;
    int size = 1;
    while (size > 0) {
        size = size - 1;
        const int reference = stack[size];
        // The leaf whose primitives this step tests: the popped one, or a child.
        int leafFirst = 0;
        int leafCount = 0;
        if (reference < 0) {
            leafFirst = leafFirstOf(reference);
            leafCount = leafCountOf(reference);
        } else {
            const gpu::BvhNode& node = scene.bvhNodes[reference];
            const ChildFloats childEntries =
                boxEntries(node, ray.origin, inverseDirection, 0.0f, tMax);
            // Every surface in range is met, in any order: no ordering of the children; one
            // leaf entered is tested at once, the rest written to the top and kept. Unrolled,
            // as in closestHit.
#pragma GCC unroll 4
            for (int c = gpu::kBvhWidth - 1; c >= 0; --c) {
                const int child = node.children[c];
                const bool enters = childEntries[c] < gpu::kInfinity;
                const bool pushed = enters && (child >= 0 || leafCount > 0);
                stack[size] = child;
                size = size + (pushed ? 1 : 0);
                if (enters && !pushed) {
                    leafFirst = leafFirstOf(child);
                    leafCount = leafCountOf(child);
                }
            }
        }
        for (int i = leafFirst; i < leafFirst + leafCount; ++i) {
            const int primitive = leafPrimitive(scene, i);
            if (intersectPrimitive(scene, primitive, ray, 0.0f, t, barycentrics, tests) &&
                t < tMax) {
                if (!shadowPasses(scene, through, primitive, tests, ray, barycentrics)) {
                    return vec3(0.0f);
                }
                // The farther root of a sphere that lets light through (tMin = the nearer).
                if (isSphere(scene, primitive) &&
                    (surfaceTestsNeeded(scene, tests) & gpu::kSurfaceTranslucent) != 0 &&
                    intersectSphere(scene.spheres[primitive], ray, t, t) && t < tMax &&
                    !shadowPasses(scene, through, primitive, tests, ray, barycentrics)) {
                    return vec3(0.0f);
                }
            }
        }
    }
    return through;
}

}  // namespace umbra::reference
