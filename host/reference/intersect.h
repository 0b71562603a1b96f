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
    bool front;  // the ray met the front of the surface (no flip; shading.md §7 step 2)
    int material;
    vec4 texcoords{0.0f};  // shading.md §3a: xy = set 0, zw = set 1
    vec4 color{1.0f};      // Cv and its alpha
};

// Each returns whether the ray hits at some t > tMin, and that t (intersectTriangle writes t
// and the barycentrics either way).
bool intersectSphere(const Sphere& sphere, const Ray& ray, float tMin, float& t);
bool intersectPlane(const Plane& plane, const Ray& ray, float tMin, float& t);
bool intersectTriangle(const Triangle& triangle, const Ray& ray, float tMin, float& t,
                       vec2& barycentrics);

// Whether a triangle's attributes index (info.z) names some.
bool hasAttributes(int attributes);

// The texture coordinates and vertex colour at a point of a triangle with attributes.
void interpolateAttributes(const PackedScene& scene, int attributes, vec2 barycentrics,
                           vec4& texcoords, vec4& color);

// Whether a primitive id is a sphere's; else whether it is a plane's (else a triangle's).
bool isSphere(const PackedScene& scene, int primitive);
bool isPlane(const PackedScene& scene, int primitive);

// A primitive's material index; `attributes` is set to its TriangleAttributes index, or
// gpu::kNoAttributes.
int materialOf(const PackedScene& scene, int primitive, int& attributes);

// The kSurface* bits of `tests` that some primitive of the scene has.
int surfaceTestsNeeded(const PackedScene& scene, int tests);

// A plane's kSurface* bits, as the shader's features leave them (intersect.glsl planeTests).
int planeTests(int tests);

// The base colour at a point of a primitive with that material and attributes; w is the
// coverage α of shading.md §2a before the alphaMode.
vec4 baseColorOf(const PackedScene& scene, const Material& material, int attributes,
                 vec2 barycentrics);

// Whether a candidate intersection counts as a hit (shading.md §2a).
bool surfaceCounts(const PackedScene& scene, int primitive, int tests, const Ray& ray,
                   vec2 barycentrics);

// A translucent surface's material as its τ reads it (intersect.glsl leaves out its textures
// where no translucent material has one).
Material translucentMaterial(const Material& material);

// τ of shading.md §4 for a surface that a shadow ray meets.
vec3 lightThrough(const PackedScene& scene, int primitive, int tests, vec2 barycentrics);

// Multiplies `through` by a candidate's τ (shading.md §4); false once it is 0.
bool shadowPasses(const PackedScene& scene, vec3& through, int primitive, int tests,
                  const Ray& ray, vec2 barycentrics);

// The closest hit with t > tMin, testing every primitive of the scene in turn (the
// reference for the BVH's closestHit of bvh.h, and --define UMBRA_BRUTE_FORCE's path).
bool closestHitBruteForce(const PackedScene& scene, const Ray& ray, float tMin, Hit& hit);

// The shadow transmittance T along a ray to tMax (shading.md §4), testing every primitive.
vec3 transmittanceBruteForce(const PackedScene& scene, const Ray& ray, float tMax);

// The tangent and its sign at a point of a normal-mapped triangle (shading.md §3b), from its
// TANGENTs or its corners and the uvs of `set`; false where it has none.
bool tangentFrame(const PackedScene& scene, const Triangle& triangle, vec2 barycentrics, int set,
                  vec3 N, vec3& T, float& w);

// N tilted by the triangle's normal map (shading.md §3b), before the two-sided flip.
vec3 mappedNormal(const PackedScene& scene, const Triangle& triangle, vec2 barycentrics, vec3 N,
                  vec4 texcoords);

// The surface at a hit: position, normals (two-sided, shading.md §2), material, and the
// interpolated texture coordinates and vertex colour (§3a).
Surface hitSurface(const PackedScene& scene, const Ray& ray, const Hit& hit);

}  // namespace umbra::reference
