// Mirrors host/reference/bvh.cpp
#ifndef UMBRA_BVH_GLSL
#define UMBRA_BVH_GLSL

#include "layout.h"
#include "intersect.glsl"

// Reads the scene through what raytrace.comp declares: `scene`, planeAt, bvhNodeAt and
// bvhPrimitiveAt. With UMBRA_BRUTE_FORCE defined, both queries test every primitive in turn.

// The rays this invocation has traced, for umbra bench (layout.h RayCounter): each
// closestHit and each occluded query is one, so the count is of rays actually cast.
uint raysCast = 0u;

// 1 + 2 gamma(3) (PBRT): the slab test's rounding can only make the exit this much too
// early, so a box that a ray touches is never missed.
const float kBoxSlack = 1.00000036;

// A BVH primitive: a sphere id, or a triangle's (layout.h primitive ids).
bool intersectPrimitive(int primitive, Ray ray, float tMin, out float t, out vec2 barycentrics) {
    ivec4 counts = scene.counts;
    if (primitive < counts.x) return intersectSphere(sphereAt(primitive), ray, tMin, t);
    return intersectTriangle(triangleAt(primitive - counts.x - counts.y), ray, tMin, t,
                             barycentrics);
}

// --- The slab test with precomputed inverse direction ---
precise float boxEntry(BvhNode node, vec3 origin, vec3 inverseDirection, float tMin,
                       float tMax) {
    precise vec3 t0 = (vec3(node.lower) - origin) * inverseDirection;
    precise vec3 t1 = (vec3(node.upper) - origin) * inverseDirection;
    precise vec3 near = min(t0, t1);
    precise vec3 far = max(t0, t1);
    precise float enter = max(max(near.x, near.y), max(near.z, tMin));
    precise float exit = min(min(far.x, far.y), min(far.z, tMax));
    return enter <= exit * kBoxSlack ? enter : kInfinity;
}

precise vec3 inverseOf(vec3 direction) {
    precise vec3 safe = direction;
    for (int axis = 0; axis < 3; ++axis) {
        if (abs(safe[axis]) < 1e-30) safe[axis] = safe[axis] < 0.0 ? -1e-30 : 1e-30;
    }
    return vec3(1.0) / safe;
}

// --- shading.md §2: closest hit — planes one by one, then the BVH, nearer child first ---
bool closestHit(Ray ray, float tMin, out Hit hit) {
    raysCast = raysCast + 1u;
#ifdef UMBRA_BRUTE_FORCE
    return closestHitBruteForce(ray, tMin, hit);
#else
    ivec4 counts = scene.counts;
    hit.t = kInfinity;
    hit.primitive = kNoPrimitive;
    precise float t = 0.0;
    precise vec2 barycentrics = vec2(0.0);
    for (int i = 0; i < counts.y; ++i) {
        if (intersectPlane(planeAt(i), ray, tMin, t) && t < hit.t) {
            hit.t = t;
            hit.primitive = counts.x + i;
        }
    }
    if (scene.bvh.x == 0) return hit.primitive != kNoPrimitive;

    precise vec3 inverseDirection = inverseOf(ray.direction);
    int stack[kBvhStackSize];
    float entries[kBvhStackSize];
    int size = 0;
    precise float rootEntry = boxEntry(bvhNodeAt(0), ray.origin, inverseDirection, tMin, hit.t);
    if (rootEntry < kInfinity) {
        stack[size] = 0;
        entries[size] = rootEntry;
        size = size + 1;
    }
    while (size > 0) {
        size = size - 1;
        if (entries[size] > hit.t) continue;  // a nearer hit was found since it was pushed
        BvhNode node = bvhNodeAt(stack[size]);
        int count = floatBitsToInt(node.lower.w);
        int link = floatBitsToInt(node.upper.w);
        if (count > 0) {
            for (int i = link; i < link + count; ++i) {
                int primitive = bvhPrimitiveAt(i);
                if (intersectPrimitive(primitive, ray, tMin, t, barycentrics) &&
                    t < hit.t) {
                    hit.t = t;
                    hit.primitive = primitive;
                    hit.barycentrics = barycentrics;
                }
            }
        } else {
            int nearer = stack[size] + 1;
            int farther = link;
            precise float nearerEntry =
                boxEntry(bvhNodeAt(nearer), ray.origin, inverseDirection, tMin, hit.t);
            precise float fartherEntry =
                boxEntry(bvhNodeAt(farther), ray.origin, inverseDirection, tMin, hit.t);
            if (fartherEntry < nearerEntry) {
                int swappedNode = nearer;
                nearer = farther;
                farther = swappedNode;
                precise float swappedEntry = nearerEntry;
                nearerEntry = fartherEntry;
                fartherEntry = swappedEntry;
            }
            // Popped last in, first out: the nearer child is visited first.
            if (fartherEntry < kInfinity) {
                stack[size] = farther;
                entries[size] = fartherEntry;
                size = size + 1;
            }
            if (nearerEntry < kInfinity) {
                stack[size] = nearer;
                entries[size] = nearerEntry;
                size = size + 1;
            }
        }
    }
    return hit.primitive != kNoPrimitive;
#endif
}

// --- shading.md §4: any hit in (0, tMax) blocks the light; stop at the first ---
bool occluded(Ray ray, float tMax) {
    raysCast = raysCast + 1u;
#ifdef UMBRA_BRUTE_FORCE
    return occludedBruteForce(ray, tMax);
#else
    ivec4 counts = scene.counts;
    precise float t = 0.0;
    precise vec2 barycentrics = vec2(0.0);
    for (int i = 0; i < counts.y; ++i) {
        if (intersectPlane(planeAt(i), ray, 0.0, t) && t < tMax) return true;
    }
    if (scene.bvh.x == 0) return false;

    precise vec3 inverseDirection = inverseOf(ray.direction);
    int stack[kBvhStackSize];
    int size = 0;
    stack[size] = 0;
    size = size + 1;
    while (size > 0) {
        size = size - 1;
        int index = stack[size];
        BvhNode node = bvhNodeAt(index);
        if (boxEntry(node, ray.origin, inverseDirection, 0.0, tMax) == kInfinity) continue;
        int count = floatBitsToInt(node.lower.w);
        int link = floatBitsToInt(node.upper.w);
        if (count > 0) {
            for (int i = link; i < link + count; ++i) {
                if (intersectPrimitive(bvhPrimitiveAt(i), ray, 0.0, t,
                                       barycentrics) &&
                    t < tMax) {
                    return true;
                }
            }
        } else {
            // Any occluder will do: no ordering of the children.
            stack[size] = link;
            stack[size + 1] = index + 1;
            size = size + 2;
        }
    }
    return false;
#endif
}

#endif
