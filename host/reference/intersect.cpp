// Mirrors shaders/intersect.glsl
#include "reference/intersect.h"

#include "pack/pack.h"
#include "reference/material.h"
#include "reference/texture.h"

namespace umbra::reference {

// --- shading.md §2: sphere — the smaller root > tMin, else the larger ---
bool intersectSphere(const Sphere& sphere, const Ray& ray, float tMin, float& t) {
    const vec3 center = vec3(sphere.centerRadius);
    const float radius = sphere.centerRadius.w;
    const vec3 oc = ray.origin - center;
    const float a = dot(ray.direction, ray.direction);
    const float b = dot(oc, ray.direction);
    const float c = dot(oc, oc) - radius * radius;
    const float discriminant = b * b - a * c;
    if (discriminant < 0.0f) return false;
    const float root = sqrt(discriminant);
    const float nearer = (-b - root) / a;
    if (nearer > tMin) {
        t = nearer;
        return true;
    }
    const float farther = (-b + root) / a;
    if (farther > tMin) {
        t = farther;
        return true;
    }
    return false;
}

// --- shading.md §2: plane — no hit when |D · n| < 1e-8 ---
bool intersectPlane(const Plane& plane, const Ray& ray, float tMin, float& t) {
    const vec3 normal = vec3(plane.normal);
    const float denominator = dot(ray.direction, normal);
    if (abs(denominator) < gpu::kPlaneParallelLimit) return false;
    const float candidate = dot(vec3(plane.point) - ray.origin, normal) / denominator;
    if (candidate > tMin) {
        t = candidate;
        return true;
    }
    return false;
}

// --- shading.md §2: triangle — Möller–Trumbore, no hit when |det| < 1e-12 ---
bool intersectTriangle(const Triangle& triangle, const Ray& ray, float tMin, float& t,
                       vec2& barycentrics) {
    const vec3 v0 = vec3(triangle.vertex0);
    const vec3 edge1 = vec3(triangle.vertex1) - v0;
    const vec3 edge2 = vec3(triangle.vertex2) - v0;
    const vec3 p = cross(ray.direction, edge2);
    const float determinant = dot(edge1, p);
    const float inverse = 1.0f / determinant;
    const vec3 s = ray.origin - v0;
    const float b1 = dot(s, p) * inverse;
    const vec3 q = cross(s, edge1);
    const float b2 = dot(ray.direction, q) * inverse;
    const float candidate = dot(edge2, q) * inverse;
    // Every condition computed, then combined, as in the shader (for lavapipe, where every
    // path runs anyway); here it measured the same as the early returns did. t and the
    // barycentrics are written either way, as the shader's out parameters are; callers read
    // them only at a hit.
    const bool hit = !(abs(determinant) < gpu::kTriangleParallelLimit) &
                     !(b1 < 0.0f || b1 > 1.0f) & !(b2 < 0.0f || b1 + b2 > 1.0f) &
                     (candidate > tMin);
    t = candidate;
    barycentrics = vec2(b1, b2);
    return hit;
}

// Whether a triangle has attributes (its info.z): texture coordinates and vertex colours.
// The shader also asks its specialization (kSceneTriangleAttributes); the reference branches.
bool hasAttributes(int attributes) { return attributes != gpu::kNoAttributes; }

// --- shading.md §3a: the texture coordinates and vertex colour at barycentrics (b1, b2) of
// a triangle, from its attributes (an index into the TriangleAttributes) ---
void interpolateAttributes(const PackedScene& scene, int attributes, vec2 barycentrics,
                           vec4& texcoords, vec4& color) {
    const TriangleAttributes corners = scene.triangleAttributes[attributes];
    const float b1 = barycentrics.x;
    const float b2 = barycentrics.y;
    const float b0 = 1.0f - b1 - b2;
    const vec4 interpolatedTexcoords =
        b0 * corners.texcoords0 + b1 * corners.texcoords1 + b2 * corners.texcoords2;
    // The same interpolation, written so that white corners give exactly §3a's default white
    // (the shader leaves it out of a scene whose colours are all white).
    const vec4 interpolatedColor = corners.color0 + b1 * (corners.color1 - corners.color0) +
                                   b2 * (corners.color2 - corners.color0);
    texcoords = interpolatedTexcoords;
    color = interpolatedColor;
}

// Whether a primitive id is a sphere's; else whether it is a plane's (the rest are triangles').
// The shader's specialization also leaves out the kinds a scene lacks.
bool isSphere(const PackedScene& scene, int primitive) {
    return primitive < scene.uniforms.counts.x;
}
bool isPlane(const PackedScene& scene, int primitive) {
    return primitive < scene.uniforms.counts.x + scene.uniforms.counts.y;
}

// A primitive's material, and its attributes (kNoAttributes but for some triangles).
int materialOf(const PackedScene& scene, int primitive, int& attributes) {
    const ivec4 counts = scene.uniforms.counts;
    attributes = gpu::kNoAttributes;
    if (isSphere(scene, primitive)) return scene.spheres[primitive].info.x;
    if (isPlane(scene, primitive)) return scene.planes[primitive - counts.x].info.x;
    const Triangle& triangle = scene.triangles[primitive - counts.x - counts.y];
    attributes = triangle.info.z;
    return triangle.info.x;
}

// The tests of a primitive's kSurface* bits that this scene needs (layout.h): the shader
// has them as a specialization constant, the reference reads the same bits from the uniforms.
int surfaceTestsNeeded(const PackedScene& scene, int tests) {
    return tests & scene.uniforms.tracing.z;
}

// A plane's kSurface* bits: the shader leaves out those that no plane has (its features); the
// reference has no features, so its planes' bits are all there is.
int planeTests(int tests) { return tests; }

// --- shading.md §3a, §2a: the base colour at a point of a primitive's surface (w: the coverage
// α before its alphaMode), from its attributes ---
vec4 baseColorOf(const PackedScene& scene, const Material& material, int attributes,
                 vec2 barycentrics) {
    vec4 texcoords = vec4(0.0f);
    vec4 color = vec4(1.0f);
    if (hasAttributes(attributes)) {
        interpolateAttributes(scene, attributes, barycentrics, texcoords, color);
    }
    return baseColor(scene, material, texcoords, color);
}

// --- shading.md §2a: whether a candidate intersection counts as a hit: not the back of a
// single-sided triangle, nor where a masked surface's α is below its cutoff. `tests` are the
// primitive's kSurface* bits ---
bool surfaceCounts(const PackedScene& scene, int primitive, int tests, const Ray& ray,
                   vec2 barycentrics) {
    tests = surfaceTestsNeeded(scene, tests);
    if ((tests & gpu::kSurfaceSingleSided) != 0) {
        const Triangle& triangle =
            scene.triangles[primitive - scene.uniforms.counts.x - scene.uniforms.counts.y];
        const vec3 v0 = vec3(triangle.vertex0);
        const vec3 front = cross(vec3(triangle.vertex1) - v0, vec3(triangle.vertex2) - v0);
        if (dot(front, ray.direction) > 0.0f) return false;
    }
    if ((tests & gpu::kSurfaceMasked) != 0) {
        int attributes;
        const Material& material = scene.materials[materialOf(scene, primitive, attributes)];
        if (baseColorOf(scene, material, attributes, barycentrics).w < material.emissive.w) {
            return false;
        }
    }
    return true;
}

// A translucent surface's material as its τ reads it. The shader leaves its textures out where
// no translucent material has one (its features); the reference has no features, and samples
// where the material's indices say.
Material translucentMaterial(const Material& material) { return material; }

// --- shading.md §4: the light a surface met by a shadow ray lets through,
// τ = (1 - α) + α k_t: nothing unless it is translucent; a glTF material's k_t varies ---
vec3 lightThrough(const PackedScene& scene, int primitive, int tests, vec2 barycentrics) {
    if ((surfaceTestsNeeded(scene, tests) & gpu::kSurfaceTranslucent) == 0) return vec3(0.0f);
    int attributes;
    const Material material =
        translucentMaterial(scene.materials[materialOf(scene, primitive, attributes)]);
    const bool metallicRoughness = isMetallicRoughness(material);
    float alpha = 1.0f;
    vec3 transmissive = vec3(material.transmissive);
    if (material.info.y == gpu::kAlphaBlend || metallicRoughness) {
        vec4 texcoords = vec4(0.0f);
        vec4 color = vec4(1.0f);
        if (hasAttributes(attributes)) {
            interpolateAttributes(scene, attributes, barycentrics, texcoords, color);
        }
        const vec4 base = baseColor(scene, material, texcoords, color);
        if (material.info.y == gpu::kAlphaBlend) alpha = base.w;
        if (metallicRoughness) {
            transmissive =
                transmittedColor(vec3(base), metallicRoughnessAt(scene, material, texcoords));
        }
    }
    return vec3(1.0f - alpha) + alpha * transmissive;
}

// --- shading.md §4: a shadow ray meets a candidate surface; its τ multiplies `through`
// unless §2a says it is not there. False once no light gets through (at once for an
// opaque surface, as in v1) ---
bool shadowPasses(const PackedScene& scene, vec3& through, int primitive, int tests,
                  const Ray& ray, vec2 barycentrics) {
    if (surfaceTestsNeeded(scene, tests) == 0) return false;
    if (!surfaceCounts(scene, primitive, tests, ray, barycentrics)) return true;
    through = through * lightThrough(scene, primitive, tests, barycentrics);
    return through.x > 0.0f || through.y > 0.0f || through.z > 0.0f;
}

// --- shading.md §2, §2a: closest hit; primitive ids: spheres, then planes, then triangles ---
bool closestHitBruteForce(const PackedScene& scene, const Ray& ray, float tMin, Hit& hit) {
    const ivec4 counts = scene.uniforms.counts;
    hit.primitive = gpu::kNoPrimitive;
    float t = 0.0f;
    const vec2 none(0.0f);
    for (int i = 0; i < counts.x; ++i) {
        const Sphere& sphere = scene.spheres[i];
        if (intersectSphere(sphere, ray, tMin, t) &&
            (hit.primitive == gpu::kNoPrimitive || t < hit.t) &&
            surfaceCounts(scene, i, sphere.info.y, ray, none)) {
            hit.t = t;
            hit.primitive = i;
        }
    }
    for (int i = 0; i < counts.y; ++i) {
        const Plane& plane = scene.planes[i];
        if (intersectPlane(plane, ray, tMin, t) &&
            (hit.primitive == gpu::kNoPrimitive || t < hit.t) &&
            surfaceCounts(scene, counts.x + i, planeTests(plane.info.y), ray, none)) {
            hit.t = t;
            hit.primitive = counts.x + i;
        }
    }
    vec2 barycentrics(0.0f);
    for (int i = 0; i < counts.z; ++i) {
        const Triangle& triangle = scene.triangles[i];
        if (intersectTriangle(triangle, ray, tMin, t, barycentrics) &&
            (hit.primitive == gpu::kNoPrimitive || t < hit.t) &&
            surfaceCounts(scene, counts.x + counts.y + i, triangle.info.w, ray, barycentrics)) {
            hit.t = t;
            hit.primitive = counts.x + counts.y + i;
            hit.barycentrics = barycentrics;
        }
    }
    return hit.primitive != gpu::kNoPrimitive;
}

// --- shading.md §4: the product of τ over every surface in (0, tMax), a sphere at both
// roots; 0 at the first opaque one ---
vec3 transmittanceBruteForce(const PackedScene& scene, const Ray& ray, float tMax) {
    const ivec4 counts = scene.uniforms.counts;
    vec3 through(1.0f);
    float t = 0.0f;
    const vec2 none(0.0f);
    for (int i = 0; i < counts.x; ++i) {
        const Sphere& sphere = scene.spheres[i];
        if (intersectSphere(sphere, ray, 0.0f, t) && t < tMax) {
            if (!shadowPasses(scene, through, i, sphere.info.y, ray, none)) return vec3(0.0f);
            if (intersectSphere(sphere, ray, t, t) && t < tMax &&
                !shadowPasses(scene, through, i, sphere.info.y, ray, none)) {
                return vec3(0.0f);
            }
        }
    }
    for (int i = 0; i < counts.y; ++i) {
        const Plane& plane = scene.planes[i];
        if (intersectPlane(plane, ray, 0.0f, t) && t < tMax &&
            !shadowPasses(scene, through, counts.x + i, planeTests(plane.info.y), ray, none)) {
            return vec3(0.0f);
        }
    }
    vec2 barycentrics(0.0f);
    for (int i = 0; i < counts.z; ++i) {
        const Triangle& triangle = scene.triangles[i];
        if (intersectTriangle(triangle, ray, 0.0f, t, barycentrics) && t < tMax &&
            !shadowPasses(scene, through, counts.x + counts.y + i, triangle.info.w, ray,
                          barycentrics)) {
            return vec3(0.0f);
        }
    }
    return through;
}

// --- shading.md §3b: the tangent T and its sign w at a hit of a normal-mapped triangle, from
// its glTF TANGENTs or else from its corners and the uvs of `set`; false where it has none ---
bool tangentFrame(const PackedScene& scene, const Triangle& triangle, vec2 barycentrics, int set,
                  vec3 N, vec3& T, float& w) {
    const float b1 = barycentrics.x;
    const float b2 = barycentrics.y;
    if ((triangle.info.y & gpu::kTriangleTangents) != 0) {
        const TriangleTangents corners = scene.triangleTangents[triangle.info.z];
        T = (1.0f - b1 - b2) * vec3(corners.tangent0) + b1 * vec3(corners.tangent1) +
            b2 * vec3(corners.tangent2);
        w = corners.tangent0.w;
        return true;
    }
    if (triangle.info.z == gpu::kNoAttributes) return false;  // every uv is (0, 0)
    const TriangleAttributes corners = scene.triangleAttributes[triangle.info.z];
    const vec3 v0 = vec3(triangle.vertex0);
    const vec3 e1 = vec3(triangle.vertex1) - v0;
    const vec3 e2 = vec3(triangle.vertex2) - v0;
    const vec2 uv0 = texcoordSet(corners.texcoords0, set);
    const vec2 d1 = texcoordSet(corners.texcoords1, set) - uv0;
    const vec2 d2 = texcoordSet(corners.texcoords2, set) - uv0;
    const float r = d1.x * d2.y - d2.x * d1.y;
    if (!(abs(r) >= gpu::kSmallestTangentUvArea)) return false;
    const vec3 tangent = (e1 * d2.y - e2 * d1.y) / r;
    const vec3 towardsV = (e2 * d1.x - e1 * d2.x) / r;
    T = tangent;
    w = dot(cross(N, tangent), -towardsV) < 0.0f ? -1.0f : 1.0f;
    return true;
}

// --- shading.md §3b: the shading normal N (before the two-sided flip) of a normal-mapped
// triangle, tilted by its material's normal map ---
vec3 mappedNormal(const PackedScene& scene, const Triangle& triangle, vec2 barycentrics, vec3 N,
                  vec4 texcoords) {
    const Material& material = scene.materials[triangle.info.x];
    const int normalTexture = material.textures.z;
    vec3 T;
    float w;
    const int set = scene.textures[normalTexture].image.w;
    if (!tangentFrame(scene, triangle, barycentrics, set, N, T, w)) return N;
    const vec3 projected = T - N * dot(N, T);
    if (!(length(projected) >= gpu::kSmallestTangent)) return N;
    const vec3 tangent = normalize(projected);
    const vec3 bitangent = w * cross(N, tangent);
    const float scale = material.ambient.w;
    const vec3 t =
        vec3(sampleTexture(scene, normalTexture, texcoords, gpu::kTexelsLinear));
    const vec3 n = (2.0f * t - 1.0f) * vec3(scale, scale, 1.0f);
    return normalize(n.x * tangent + n.y * bitangent + n.z * N);
}

// --- shading.md §2, §3b: normals (a normal map's too); two-sided — flip both when
// Ng · D > 0 ---
Surface hitSurface(const PackedScene& scene, const Ray& ray, const Hit& hit) {
    const ivec4 counts = scene.uniforms.counts;
    Surface surface;
    surface.position = ray.origin + hit.t * ray.direction;
    surface.texcoords = vec4(0.0f);
    surface.color = vec4(1.0f);
    if (isSphere(scene, hit.primitive)) {
        const Sphere sphere = scene.spheres[hit.primitive];
        surface.geometricNormal =
            (surface.position - vec3(sphere.centerRadius)) / sphere.centerRadius.w;
        surface.normal = surface.geometricNormal;
        surface.material = sphere.info.x;
    } else if (isPlane(scene, hit.primitive)) {
        const Plane plane = scene.planes[hit.primitive - counts.x];
        surface.geometricNormal = normalize(vec3(plane.normal));
        surface.normal = surface.geometricNormal;
        surface.material = plane.info.x;
    } else {
        const Triangle triangle = scene.triangles[hit.primitive - counts.x - counts.y];
        const vec3 v0 = vec3(triangle.vertex0);
        surface.geometricNormal =
            normalize(cross(vec3(triangle.vertex1) - v0, vec3(triangle.vertex2) - v0));
        if ((triangle.info.y & gpu::kTriangleVertexNormals) != 0) {
            const float b1 = hit.barycentrics.x;
            const float b2 = hit.barycentrics.y;
            surface.normal = normalize((1.0f - b1 - b2) * vec3(triangle.normal0) +
                                       b1 * vec3(triangle.normal1) + b2 * vec3(triangle.normal2));
        } else {
            surface.normal = surface.geometricNormal;
        }
        surface.material = triangle.info.x;
        if (hasAttributes(triangle.info.z)) {
            interpolateAttributes(scene, triangle.info.z, hit.barycentrics, surface.texcoords,
                                  surface.color);
        }
        if ((triangle.info.y & gpu::kTriangleNormalMapped) != 0) {
            surface.normal =
                mappedNormal(scene, triangle, hit.barycentrics, surface.normal, surface.texcoords);
        }
    }
    surface.front = !(dot(surface.geometricNormal, ray.direction) > 0.0f);
    if (!surface.front) {
        surface.geometricNormal = -surface.geometricNormal;
        surface.normal = -surface.normal;
    }
    return surface;
}

}  // namespace umbra::reference
