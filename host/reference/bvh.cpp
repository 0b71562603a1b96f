// Mirrors shaders/bvh.glsl
#include "reference/bvh.h"

#include <bit>

#include "pack/pack.h"

namespace umbra::reference {

namespace {

// 1 + 2 gamma(3) (PBRT): the slab test's rounding can only make the exit this much too
// early, so a box that a ray touches is never missed.
constexpr float kBoxSlack = 1.00000036f;
constexpr float kInfinity = INFINITY;

int floatBitsToInt(float value) { return std::bit_cast<int>(value); }

// A BVH primitive: a sphere id, or a triangle's (shaders/layout.h primitive ids).
bool intersectPrimitive(const PackedScene& scene, int primitive, const Ray& ray, float tMin,
                        float& t, vec2& barycentrics) {
    const ivec4 counts = scene.uniforms.counts;
    if (primitive < counts.x) return intersectSphere(scene.spheres[primitive], ray, tMin, t);
    return intersectTriangle(scene.triangles[primitive - counts.x - counts.y], ray, tMin, t,
                             barycentrics);
}

}  // namespace

thread_local std::uint32_t raysCast = 0;

// --- The slab test with precomputed inverse direction ---
float boxEntry(const gpu::BvhNode& node, vec3 origin, vec3 inverseDirection, float tMin,
               float tMax) {
    const vec3 t0 = (vec3(node.lower) - origin) * inverseDirection;
    const vec3 t1 = (vec3(node.upper) - origin) * inverseDirection;
    const vec3 near = min(t0, t1);
    const vec3 far = max(t0, t1);
    const float enter = max(max(near.x, near.y), max(near.z, tMin));
    const float exit = min(min(far.x, far.y), min(far.z, tMax));
    return enter <= exit * kBoxSlack ? enter : kInfinity;
}

vec3 inverseOf(vec3 direction) {
    vec3 safe = direction;
    for (int axis = 0; axis < 3; ++axis) {
        if (abs(safe[axis]) < 1e-30f) safe[axis] = safe[axis] < 0.0f ? -1e-30f : 1e-30f;
    }
    return vec3(1.0f) / safe;
}

// --- shading.md §2: closest hit — planes one by one, then the BVH, nearer child first ---
bool closestHit(const PackedScene& scene, const Ray& ray, float tMin, Hit& hit) {
    raysCast = raysCast + 1;
    const ivec4 counts = scene.uniforms.counts;
    hit.t = kInfinity;
    hit.primitive = gpu::kNoPrimitive;
    float t = 0.0f;
    vec2 barycentrics(0.0f);
    for (int i = 0; i < counts.y; ++i) {
        if (intersectPlane(scene.planes[i], ray, tMin, t) && t < hit.t) {
            hit.t = t;
            hit.primitive = counts.x + i;
        }
    }
    if (scene.uniforms.bvh.x == 0) return hit.primitive != gpu::kNoPrimitive;

    const vec3 inverseDirection = inverseOf(ray.direction);
    int stack[gpu::kBvhStackSize];
    float entries[gpu::kBvhStackSize];
    int size = 0;
    const float rootEntry = boxEntry(scene.bvhNodes[0], ray.origin, inverseDirection, tMin, hit.t);
    if (rootEntry < kInfinity) {
        stack[size] = 0;
        entries[size] = rootEntry;
        size = size + 1;
    }
    while (size > 0) {
        size = size - 1;
        if (entries[size] > hit.t) continue;  // a nearer hit was found since it was pushed
        const gpu::BvhNode node = scene.bvhNodes[stack[size]];
        const int count = floatBitsToInt(node.lower.w);
        const int link = floatBitsToInt(node.upper.w);
        if (count > 0) {
            for (int i = link; i < link + count; ++i) {
                const int primitive = scene.bvhPrimitives[i];
                if (intersectPrimitive(scene, primitive, ray, tMin, t, barycentrics) &&
                    t < hit.t) {
                    hit.t = t;
                    hit.primitive = primitive;
                    hit.barycentrics = barycentrics;
                }
            }
        } else {
            int nearer = stack[size] + 1;
            int farther = link;
            float nearerEntry =
                boxEntry(scene.bvhNodes[nearer], ray.origin, inverseDirection, tMin, hit.t);
            float fartherEntry =
                boxEntry(scene.bvhNodes[farther], ray.origin, inverseDirection, tMin, hit.t);
            if (fartherEntry < nearerEntry) {
                const int swappedNode = nearer;
                nearer = farther;
                farther = swappedNode;
                const float swappedEntry = nearerEntry;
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
    return hit.primitive != gpu::kNoPrimitive;
}

// --- shading.md §4: any hit in (0, tMax) blocks the light; stop at the first ---
bool occluded(const PackedScene& scene, const Ray& ray, float tMax) {
    raysCast = raysCast + 1;
    const ivec4 counts = scene.uniforms.counts;
    float t = 0.0f;
    vec2 barycentrics(0.0f);
    for (int i = 0; i < counts.y; ++i) {
        if (intersectPlane(scene.planes[i], ray, 0.0f, t) && t < tMax) return true;
    }
    if (scene.uniforms.bvh.x == 0) return false;

    const vec3 inverseDirection = inverseOf(ray.direction);
    int stack[gpu::kBvhStackSize];
    int size = 0;
    stack[size] = 0;
    size = size + 1;
    while (size > 0) {
        size = size - 1;
        const int index = stack[size];
        const gpu::BvhNode node = scene.bvhNodes[index];
        if (boxEntry(node, ray.origin, inverseDirection, 0.0f, tMax) == kInfinity) continue;
        const int count = floatBitsToInt(node.lower.w);
        const int link = floatBitsToInt(node.upper.w);
        if (count > 0) {
            for (int i = link; i < link + count; ++i) {
                if (intersectPrimitive(scene, scene.bvhPrimitives[i], ray, 0.0f, t,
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
}

}  // namespace umbra::reference
