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

// Entry i of the BVH primitive list. The triangles are stored in leaf order (layout.h), so in
// a scene without spheres entry i is triangle i and the list need not be read: on lavapipe
// its fetch is a gather, 4% of bumpy-100k's frame.
int leafPrimitive(int i) {
    if (!sceneHas(kSceneSpheres)) return scene.counts.x + scene.counts.y + i;
    return bvhPrimitiveAt(i);
}

// --- The slab test of a node's child boxes, with precomputed inverse direction ---
// Where the ray enters each child's box, if it does within (tMin, tMax); else infinity. All
// four at once from the node's axis-by-axis bounds (layout.h BvhNode): on lavapipe the
// vector form ran 9% faster than a loop over the children.
precise vec4 boxEntries(BvhNode node, vec3 origin, vec3 inverseDirection, float tMin,
                        float tMax) {
    precise vec4 x0 = (node.lowerX - origin.x) * inverseDirection.x;
    precise vec4 x1 = (node.upperX - origin.x) * inverseDirection.x;
    precise vec4 y0 = (node.lowerY - origin.y) * inverseDirection.y;
    precise vec4 y1 = (node.upperY - origin.y) * inverseDirection.y;
    precise vec4 z0 = (node.lowerZ - origin.z) * inverseDirection.z;
    precise vec4 z1 = (node.upperZ - origin.z) * inverseDirection.z;
    precise vec4 enter = max(max(min(x0, x1), min(y0, y1)), max(min(z0, z1), vec4(tMin)));
    precise vec4 exit = min(min(max(x0, x1), max(y0, y1)), min(max(z0, z1), vec4(tMax)));
    return mix(vec4(kInfinity), enter, lessThanEqual(enter, exit * kBoxSlack));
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

// A traversal stack entry is a traversal reference (layout.h): an inner node's index (>= 0),
// or a leaf, negative: the complement of its first entry in the BVH primitive list, shifted
// by kBvhLeafCountBits, and its count.
int leafFirstOf(int reference) { return ~reference >> kBvhLeafCountBits; }
int leafCountOf(int reference) { return ~reference & kBvhLeafCountMask; }

// Children i and j in the order of their entries, nearer first.
void orderPair(inout vec4 entries, inout ivec4 children, int i, int j) {
    precise float entryI = entries[i];
    precise float entryJ = entries[j];
    int childI = children[i];
    int childJ = children[j];
    bool swapped = entryJ < entryI;
    entries[i] = swapped ? entryJ : entryI;
    entries[j] = swapped ? entryI : entryJ;
    children[i] = swapped ? childJ : childI;
    children[j] = swapped ? childI : childJ;
}

// A node's children in the order of their entries, nearest first, those the ray misses
// (entry infinity) last: a sorting network, the same five exchanges for every ray.
void nearestFirst(inout vec4 entries, inout ivec4 children) {
    orderPair(entries, children, 0, 1);
    orderPair(entries, children, 2, 3);
    orderPair(entries, children, 0, 2);
    orderPair(entries, children, 1, 3);
    orderPair(entries, children, 1, 2);
}

// --- shading.md §2, §2a: closest hit — planes one by one, then the BVH, nearest child first ---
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
    for (int i = 0; sceneHas(kScenePlanes) && i < counts.y; ++i) {
        Plane plane = planeAt(i);
        if (intersectPlane(plane, ray, tMin, t) && t < hit.t &&
            surfaceCounts(counts.x + i, planeTests(plane.info.y), ray, barycentrics)) {
            hit.t = t;
            hit.primitive = counts.x + i;
        }
    }
    if (scene.bvh.x == 0) return hit.primitive != kNoPrimitive;

    precise vec3 inverseDirection = inverseOf(ray.direction);
    // What is still to visit (inner nodes, and leaves other than the nearest child), and the
    // bits of where the ray enters it: one array, because lavapipe stores to it lane by lane.
    // The root's box is never tested: its children's are.
    ivec2 stack[kBvhStackSize];
    stack[0] = ivec2(0, floatBitsToInt(tMin));
    int size = 1;
    while (size > 0) {
        size = size - 1;
        ivec2 popped = stack[size];
        // A nearer hit was found since it was pushed.
        if (intBitsToFloat(popped.y) > hit.t) continue;
        int reference = popped.x;
        // The leaf whose primitives this step tests: the popped one, or the nearest child.
        int leafFirst = 0;
        int leafCount = 0;
        if (reference < 0) {
            leafFirst = leafFirstOf(reference);
            leafCount = leafCountOf(reference);
        } else {
            BvhNode node = bvhNodeAt(reference);
            precise vec4 childEntries =
                boxEntries(node, ray.origin, inverseDirection, tMin, hit.t);
            ivec4 children = node.children;
            nearestFirst(childEntries, children);
            // Popped last in, first out: the farthest pushed first, so the nearest child is
            // visited next; a nearest leaf at once. Every child is written to the top and kept
            // only if the ray enters it: no branch for lavapipe to predicate, and each write
            // lands where a kept child could (BvhStats::stackNeed).
            for (int c = kBvhWidth - 1; c > 0; --c) {
                stack[size] = ivec2(children[c], floatBitsToInt(childEntries[c]));
                size = size + (childEntries[c] < kInfinity ? 1 : 0);
            }
            bool entersNearest = childEntries[0] < kInfinity;
            stack[size] = ivec2(children[0], floatBitsToInt(childEntries[0]));
            size = size + (entersNearest && children[0] >= 0 ? 1 : 0);
            if (entersNearest && children[0] < 0) {
                leafFirst = leafFirstOf(children[0]);
                leafCount = leafCountOf(children[0]);
            }
        }
        for (int i = leafFirst; i < leafFirst + leafCount; ++i) {
            int primitive = leafPrimitive(i);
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
    for (int i = 0; sceneHas(kScenePlanes) && i < counts.y; ++i) {
        Plane plane = planeAt(i);
        if (intersectPlane(plane, ray, 0.0, t) && t < tMax &&
            !shadowPasses(through, counts.x + i, planeTests(plane.info.y), ray, barycentrics)) {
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
        // The leaf whose primitives this step tests: the popped one, or a child.
        int leafFirst = 0;
        int leafCount = 0;
        if (reference < 0) {
            leafFirst = leafFirstOf(reference);
            leafCount = leafCountOf(reference);
        } else {
            BvhNode node = bvhNodeAt(reference);
            precise vec4 childEntries =
                boxEntries(node, ray.origin, inverseDirection, 0.0, tMax);
            // Every surface in range is met, in any order: no ordering of the children; one
            // leaf entered is tested at once, the rest written to the top and kept.
            for (int c = kBvhWidth - 1; c >= 0; --c) {
                int child = node.children[c];
                bool enters = childEntries[c] < kInfinity;
                bool pushed = enters && (child >= 0 || leafCount > 0);
                stack[size] = child;
                size = size + (pushed ? 1 : 0);
                if (enters && !pushed) {
                    leafFirst = leafFirstOf(child);
                    leafCount = leafCountOf(child);
                }
            }
        }
        for (int i = leafFirst; i < leafFirst + leafCount; ++i) {
            int primitive = leafPrimitive(i);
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
