// Mirrors shaders/bvh.glsl
#include "reference/bvh.h"

#include "pack/pack.h"

namespace umbra::reference {

namespace {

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

// Child c's box (shaders/layout.h BvhNode: axis by axis).
vec3 childLower(const gpu::BvhNode& node, int c) {
    return vec3(node.x[2 * c], node.y[2 * c], node.z[2 * c]);
}
vec3 childUpper(const gpu::BvhNode& node, int c) {
    return vec3(node.x[2 * c + 1], node.y[2 * c + 1], node.z[2 * c + 1]);
}

// --- The slab test with precomputed inverse direction ---
// Where the ray enters the box, if it does within (tMin, tMax); else infinity. Always
// inlined: GCC at -O2 left it a call, a third of the time of a frame.
[[gnu::always_inline]] inline float boxEntry(vec3 lower, vec3 upper, vec3 origin,
                                             vec3 inverseDirection, float tMin, float tMax) {
    const vec3 t0 = (lower - origin) * inverseDirection;
    const vec3 t1 = (upper - origin) * inverseDirection;
    const vec3 near = min(t0, t1);
    const vec3 far = max(t0, t1);
    const float enter = max(max(near.x, near.y), max(near.z, tMin));
    const float exit = min(min(far.x, far.y), min(far.z, tMax));
    return enter <= exit * gpu::kBoxSlack ? enter : gpu::kInfinity;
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

// A traversal stack entry: an inner node's index (>= 0), or a leaf, negative: the
// complement of its first entry in the BVH primitive list, shifted by kBvhLeafCountBits,
// and its count (layout.h).
int childReference(int link, int count) {
    return count == gpu::kBvhInnerChild ? link : ~((link << gpu::kBvhLeafCountBits) | count);
}
int leafFirstOf(int reference) {
    return ~reference >> gpu::kBvhLeafCountBits;
}
int leafCountOf(int reference) {
    return ~reference & gpu::kBvhLeafCountMask;
}

}  // namespace

thread_local std::uint32_t raysCast = 0;

// --- shading.md §2, §2a: closest hit — planes one by one, then the BVH, nearer child first ---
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
            surfaceCounts(scene, counts.x + i, plane.info.y, ray, barycentrics)) {
            hit.t = t;
            hit.primitive = counts.x + i;
        }
    }
    if (scene.uniforms.bvh.x == 0) return hit.primitive != gpu::kNoPrimitive;

    const vec3 inverseDirection = inverseOf(ray.direction);
    // What is still to visit (inner nodes, and leaves farther than their sibling), and where
    // the ray enters it. The root's box is never tested: its children's are.
    int stack[gpu::kBvhStackSize];
    float entries[gpu::kBvhStackSize];
    stack[0] = 0;
    entries[0] = tMin;
    int size = 1;
    while (size > 0) {
        size = size - 1;
        if (entries[size] > hit.t) continue;  // a nearer hit was found since it was pushed
        const int reference = stack[size];
        // The leaf whose primitives this step tests: the popped one, or the nearer child.
        int leafFirst = 0;
        int leafCount = 0;
        if (reference < 0) {
            leafFirst = leafFirstOf(reference);
            leafCount = leafCountOf(reference);
        } else {
            const gpu::BvhNode& node = scene.bvhNodes[reference];
            float nearEntry = boxEntry(childLower(node, 0), childUpper(node, 0), ray.origin,
                                       inverseDirection, tMin, hit.t);
            float farEntry = boxEntry(childLower(node, 1), childUpper(node, 1), ray.origin,
                                      inverseDirection, tMin, hit.t);
            int nearReference = childReference(node.children.x, node.children.y);
            int farReference = childReference(node.children.z, node.children.w);
            if (farEntry < nearEntry) {
                float swappedEntry = nearEntry;
                nearEntry = farEntry;
                farEntry = swappedEntry;
                int swappedReference = nearReference;
                nearReference = farReference;
                farReference = swappedReference;
            }
            // Popped last in, first out: the nearer child is visited first; a nearer leaf
            // at once.
            if (farEntry < gpu::kInfinity) {
                stack[size] = farReference;
                entries[size] = farEntry;
                size = size + 1;
            }
            if (nearEntry < gpu::kInfinity && nearReference >= 0) {
                stack[size] = nearReference;
                entries[size] = nearEntry;
                size = size + 1;
            } else if (nearEntry < gpu::kInfinity) {
                leafFirst = leafFirstOf(nearReference);
                leafCount = leafCountOf(nearReference);
            }
        }
        for (int i = leafFirst; i < leafFirst + leafCount; ++i) {
            const int primitive = scene.bvhPrimitives[i];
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
            !shadowPasses(scene, through, counts.x + i, plane.info.y, ray, barycentrics)) {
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
        // The leaf whose primitives this step tests: the popped one, or child 0.
        int leafFirst = 0;
        int leafCount = 0;
        if (reference < 0) {
            leafFirst = leafFirstOf(reference);
            leafCount = leafCountOf(reference);
        } else {
            const gpu::BvhNode& node = scene.bvhNodes[reference];
            const bool enters0 = boxEntry(childLower(node, 0), childUpper(node, 0), ray.origin,
                                          inverseDirection, 0.0f, tMax) < gpu::kInfinity;
            const bool enters1 = boxEntry(childLower(node, 1), childUpper(node, 1), ray.origin,
                                          inverseDirection, 0.0f, tMax) < gpu::kInfinity;
            const int reference0 = childReference(node.children.x, node.children.y);
            const int reference1 = childReference(node.children.z, node.children.w);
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
            const int primitive = scene.bvhPrimitives[i];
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
