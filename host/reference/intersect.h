#pragma once
// Mirrors shaders/intersect.glsl: shading.md §2 (closest hit) and §4 (shadow rays).
#include <vector>

#include "reference/glsl.h"

namespace umbra {
struct PackedScene;
}

namespace umbra::reference {

struct Hit {
    float t;
    int primitive;      // gpu::kNoPrimitive when nothing is hit
    vec2 barycentrics;  // b1, b2 for triangles
};

// What shading needs of the hit surface: P, Ng and N after the two-sided flip.
struct Surface {
    vec3 position;
    vec3 geometricNormal;
    vec3 normal;
    int material;
    vec4 texcoords{0.0f};  // shading.md §3a: xy = set 0, zw = set 1
    vec3 color{1.0f};      // Cv
};

// Each returns whether the ray hits at some t > tMin, and that t.
bool intersectSphere(const Sphere& sphere, const Ray& ray, float tMin, float& t);
bool intersectPlane(const Plane& plane, const Ray& ray, float tMin, float& t);
bool intersectTriangle(const Triangle& triangle, const Ray& ray, float tMin, float& t,
                       vec2& barycentrics);

// The closest hit with t > tMin, testing every primitive of the scene in turn (the
// reference for the BVH's closestHit of bvh.h, and --define UMBRA_BRUTE_FORCE's path).
bool closestHitBruteForce(const PackedScene& scene, const Ray& ray, float tMin, Hit& hit);

// Whether any surface is hit at t in (0, tMax), testing every primitive in turn.
bool occludedBruteForce(const PackedScene& scene, const Ray& ray, float tMax);

// The surface at a hit: position, normals (two-sided, shading.md §2), material, and the
// interpolated texture coordinates and vertex colour (§3a).
Surface hitSurface(const PackedScene& scene, const Ray& ray, const Hit& hit);

}  // namespace umbra::reference
