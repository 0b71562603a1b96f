// Mirrors host/reference/bvh.cpp
#ifndef UMBRA_BVH_GLSL
#define UMBRA_BVH_GLSL

#include "layout.h"
#include "intersect.glsl"

// Reads the scene through what raytrace.comp declares: `scene`, sceneHas, planeAt, bvhNodeAt
// and bvhPrimitiveAt. With UMBRA_BRUTE_FORCE defined, both queries test every primitive in turn.

// The rays this invocation has traced, for umbra bench (layout.h RayCounter): each
// closestHit and each transmittance query is one, so the count is of rays actually cast.
uint raysCast = 0u;

// A BVH primitive: a sphere id, or a triangle's (layout.h primitive ids). `tests` are its
// kSurface* bits.
bool intersectPrimitive(int primitive, Ray ray, float tMin, out float t, out vec2 barycentrics,
                        out int tests) {
    ivec4 counts = scene.counts;
    if (isSphere(primitive)) {
        Sphere sphere = sphereAt(primitive);
        tests = sphere.info.y;
        return intersectSphere(sphere, ray, tMin, t);
    }
    Triangle triangle = triangleAt(primitive - counts.x - counts.y);
    tests = triangle.info.w;
    return intersectTriangle(triangle, ray, tMin, t, barycentrics);
}

// Child c's box (layout.h BvhNode: axis by axis).
vec3 childLower(BvhNode node, int c) { return vec3(node.x[2 * c], node.y[2 * c], node.z[2 * c]); }
vec3 childUpper(BvhNode node, int c) {
    return vec3(node.x[2 * c + 1], node.y[2 * c + 1], node.z[2 * c + 1]);
}

// --- The slab test with precomputed inverse direction ---
// Where the ray enters the box, if it does within (tMin, tMax); else infinity.
precise float boxEntry(vec3 lower, vec3 upper, vec3 origin, vec3 inverseDirection, float tMin,
                       float tMax) {
    precise vec3 t0 = (lower - origin) * inverseDirection;
    precise vec3 t1 = (upper - origin) * inverseDirection;
    precise vec3 near = min(t0, t1);
    precise vec3 far = max(t0, t1);
    precise float enter = max(max(near.x, near.y), max(near.z, tMin));
    precise float exit = min(min(far.x, far.y), min(far.z, tMax));
    return enter <= exit * kBoxSlack ? enter : kInfinity;
}

// 1 / direction, with components too small to invert replaced by ±kSmallestDirection (layout.h).
precise vec3 inverseOf(vec3 direction) {
    precise vec3 safe = direction;
    for (int axis = 0; axis < 3; ++axis) {
        if (abs(safe[axis]) < kSmallestDirection) {
            safe[axis] = safe[axis] < 0.0 ? -kSmallestDirection : kSmallestDirection;
        }
    }
    return vec3(1.0) / safe;
}

// A traversal stack entry: an inner node's index (>= 0), or a leaf, negative: the
// complement of its first entry in the BVH primitive list, shifted by kBvhLeafCountBits,
// and its count (layout.h).
int childReference(int link, int count) {
    return count == kBvhInnerChild ? link : ~((link << kBvhLeafCountBits) | count);
}
int leafFirstOf(int reference) { return ~reference >> kBvhLeafCountBits; }
int leafCountOf(int reference) { return ~reference & kBvhLeafCountMask; }

// --- shading.md §2, §2a: closest hit — planes one by one, then the BVH, nearer child first ---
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
    int tests = 0;
    for (int i = 0; i < counts.y; ++i) {
        Plane plane = planeAt(i);
        if (intersectPlane(plane, ray, tMin, t) && t < hit.t &&
            surfaceCounts(counts.x + i, plane.info.y, ray, barycentrics)) {
            hit.t = t;
            hit.primitive = counts.x + i;
        }
    }
    if (scene.bvh.x == 0) return hit.primitive != kNoPrimitive;

    precise vec3 inverseDirection = inverseOf(ray.direction);
    // What is still to visit (inner nodes, and leaves farther than their sibling), and where
    // the ray enters it. The root's box is never tested: its children's are.
    int stack[kBvhStackSize];
    float entries[kBvhStackSize];
    stack[0] = 0;
    entries[0] = tMin;
    int size = 1;
    while (size > 0) {
        size = size - 1;
        if (entries[size] > hit.t) continue;  // a nearer hit was found since it was pushed
        int reference = stack[size];
        // The leaf whose primitives this step tests: the popped one, or the nearer child.
        int leafFirst = 0;
        int leafCount = 0;
        if (reference < 0) {
            leafFirst = leafFirstOf(reference);
            leafCount = leafCountOf(reference);
        } else {
            BvhNode node = bvhNodeAt(reference);
            precise float nearEntry = boxEntry(childLower(node, 0), childUpper(node, 0),
                                               ray.origin, inverseDirection, tMin, hit.t);
            precise float farEntry = boxEntry(childLower(node, 1), childUpper(node, 1),
                                              ray.origin, inverseDirection, tMin, hit.t);
            int nearReference = childReference(node.children.x, node.children.y);
            int farReference = childReference(node.children.z, node.children.w);
            if (farEntry < nearEntry) {
                precise float swappedEntry = nearEntry;
                nearEntry = farEntry;
                farEntry = swappedEntry;
                int swappedReference = nearReference;
                nearReference = farReference;
                farReference = swappedReference;
            }
            // Popped last in, first out: the nearer child is visited first; a nearer leaf
            // at once.
            if (farEntry < kInfinity) {
                stack[size] = farReference;
                entries[size] = farEntry;
                size = size + 1;
            }
            if (nearEntry < kInfinity && nearReference >= 0) {
                stack[size] = nearReference;
                entries[size] = nearEntry;
                size = size + 1;
            } else if (nearEntry < kInfinity) {
                leafFirst = leafFirstOf(nearReference);
                leafCount = leafCountOf(nearReference);
            }
        }
        for (int i = leafFirst; i < leafFirst + leafCount; ++i) {
            int primitive = bvhPrimitiveAt(i);
            if (intersectPrimitive(primitive, ray, tMin, t, barycentrics, tests) && t < hit.t &&
                surfaceCounts(primitive, tests, ray, barycentrics)) {
                hit.t = t;
                hit.primitive = primitive;
                hit.barycentrics = barycentrics;
            }
        }
    }
    return hit.primitive != kNoPrimitive;
#endif
}

// --- shading.md §4: the product of τ over every surface in (0, tMax), a sphere at both
// roots; 0 at the first opaque one ---
precise vec3 transmittance(Ray ray, float tMax) {
    raysCast = raysCast + 1u;
#ifdef UMBRA_BRUTE_FORCE
    return transmittanceBruteForce(ray, tMax);
#else
    ivec4 counts = scene.counts;
    precise vec3 through = vec3(1.0);
    precise float t = 0.0;
    precise vec2 barycentrics = vec2(0.0);
    int tests = 0;
    for (int i = 0; i < counts.y; ++i) {
        Plane plane = planeAt(i);
        if (intersectPlane(plane, ray, 0.0, t) && t < tMax &&
            !shadowPasses(through, counts.x + i, plane.info.y, ray, barycentrics)) {
            return vec3(0.0);
        }
    }
    if (scene.bvh.x == 0) return through;

    precise vec3 inverseDirection = inverseOf(ray.direction);
    int stack[kBvhStackSize];
    stack[0] = 0;
    int size = 1;
    while (size > 0) {
        size = size - 1;
        int reference = stack[size];
        // The leaf whose primitives this step tests: the popped one, or child 0.
        int leafFirst = 0;
        int leafCount = 0;
        if (reference < 0) {
            leafFirst = leafFirstOf(reference);
            leafCount = leafCountOf(reference);
        } else {
            BvhNode node = bvhNodeAt(reference);
            bool enters0 = boxEntry(childLower(node, 0), childUpper(node, 0), ray.origin,
                                    inverseDirection, 0.0, tMax) < kInfinity;
            bool enters1 = boxEntry(childLower(node, 1), childUpper(node, 1), ray.origin,
                                    inverseDirection, 0.0, tMax) < kInfinity;
            int reference0 = childReference(node.children.x, node.children.y);
            int reference1 = childReference(node.children.z, node.children.w);
            // Every surface in range is met, in any order: no ordering of the children.
            if (enters1) {
                stack[size] = reference1;
                size = size + 1;
            }
            if (enters0 && reference0 >= 0) {
                stack[size] = reference0;
                size = size + 1;
            } else if (enters0) {
                leafFirst = leafFirstOf(reference0);
                leafCount = leafCountOf(reference0);
            }
        }
        for (int i = leafFirst; i < leafFirst + leafCount; ++i) {
            int primitive = bvhPrimitiveAt(i);
            if (intersectPrimitive(primitive, ray, 0.0, t, barycentrics, tests) && t < tMax) {
                if (!shadowPasses(through, primitive, tests, ray, barycentrics)) return vec3(0.0);
                // The farther root of a sphere that lets light through (tMin = the nearer).
                if (isSphere(primitive) && (surfaceTestsNeeded(tests) & kSurfaceTranslucent) != 0 &&
                    intersectSphere(sphereAt(primitive), ray, t, t) && t < tMax &&
                    !shadowPasses(through, primitive, tests, ray, barycentrics)) {
                    return vec3(0.0);
                }
            }
        }
    }
    return through;
#endif
}

#endif
