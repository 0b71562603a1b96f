// Mirrors host/reference/intersect.cpp
#ifndef UMBRA_INTERSECT_GLSL
#define UMBRA_INTERSECT_GLSL

#include "layout.h"
#include "material.glsl"
#include "texture.glsl"

// Reads the scene through what raytrace.comp declares: `scene`, sceneSurfaceTests, sceneHas, sphereAt,
// planeAt, triangleAt, triangleAttributesAt, triangleTangentsAt, materialAt and textureAt.

struct Ray {
    vec3 origin;
    vec3 direction;
};

struct Hit {
    float t;
    int primitive;      // kNoPrimitive when nothing is hit
    vec2 barycentrics;  // b1, b2 for triangles
};

// What shading needs of the hit surface: P, Ng and N after the two-sided flip.
struct Surface {
    vec3 position;
    vec3 geometricNormal;
    vec3 normal;
    bool front;  // the ray met the front of the surface (no flip; shading.md §7 step 2)
    int material;
    vec4 texcoords;  // shading.md §3a: xy = set 0, zw = set 1
    vec4 color;      // Cv and its alpha
};

// --- shading.md §2: sphere — the smaller root > tMin, else the larger ---
bool intersectSphere(Sphere sphere, Ray ray, float tMin, out float t) {
    precise vec3 center = vec3(sphere.centerRadius);
    precise float radius = sphere.centerRadius.w;
    precise vec3 oc = ray.origin - center;
    precise float a = dot(ray.direction, ray.direction);
    precise float b = dot(oc, ray.direction);
    precise float c = dot(oc, oc) - radius * radius;
    precise float discriminant = b * b - a * c;
    if (discriminant < 0.0) return false;
    precise float root = sqrt(discriminant);
    precise float nearer = (-b - root) / a;
    if (nearer > tMin) {
        t = nearer;
        return true;
    }
    precise float farther = (-b + root) / a;
    if (farther > tMin) {
        t = farther;
        return true;
    }
    return false;
}

// --- shading.md §2: plane — no hit when |D · n| < 1e-8 ---
bool intersectPlane(Plane plane, Ray ray, float tMin, out float t) {
    precise vec3 normal = vec3(plane.normal);
    precise float denominator = dot(ray.direction, normal);
    if (abs(denominator) < kPlaneParallelLimit) return false;
    precise float candidate = dot(vec3(plane.point) - ray.origin, normal) / denominator;
    if (candidate > tMin) {
        t = candidate;
        return true;
    }
    return false;
}

// --- shading.md §2: triangle — Möller–Trumbore, no hit when |det| < 1e-12 ---
bool intersectTriangle(Triangle triangle, Ray ray, float tMin, out float t,
                       out vec2 barycentrics) {
    precise vec3 v0 = vec3(triangle.vertex0);
    precise vec3 edge1 = vec3(triangle.vertex1) - v0;
    precise vec3 edge2 = vec3(triangle.vertex2) - v0;
    precise vec3 p = cross(ray.direction, edge2);
    precise float determinant = dot(edge1, p);
    precise float inverse = 1.0 / determinant;
    precise vec3 s = ray.origin - v0;
    precise float b1 = dot(s, p) * inverse;
    precise vec3 q = cross(s, edge1);
    precise float b2 = dot(ray.direction, q) * inverse;
    precise float candidate = dot(edge2, q) * inverse;
    // Every condition computed, then combined: lavapipe runs every path anyway, and each
    // early return was one more mask to keep.
    bool hit = !(abs(determinant) < kTriangleParallelLimit) && !(b1 < 0.0 || b1 > 1.0) &&
               !(b2 < 0.0 || b1 + b2 > 1.0) && candidate > tMin;
    t = candidate;
    barycentrics = vec2(b1, b2);
    return hit;
}

// Whether a triangle has attributes (its info.z): texture coordinates and vertex colours.
bool hasAttributes(int attributes) {
    return sceneHas(kSceneTriangleAttributes) && attributes != kNoAttributes;
}

// --- shading.md §3a: the texture coordinates and vertex colour at barycentrics (b1, b2) of
// a triangle, from its attributes (an index into the TriangleAttributes) ---
void interpolateAttributes(int attributes, vec2 barycentrics, out vec4 texcoords,
                           out vec4 color) {
    TriangleAttributes corners = triangleAttributesAt(attributes);
    precise float b1 = barycentrics.x;
    precise float b2 = barycentrics.y;
    precise float b0 = 1.0 - b1 - b2;
    precise vec4 interpolatedTexcoords =
        b0 * corners.texcoords0 + b1 * corners.texcoords1 + b2 * corners.texcoords2;
    // The same interpolation, written so that white corners give exactly §3a's default white:
    // a scene whose colours are all white (kSceneVertexColours) then leaves it out.
    precise vec4 interpolatedColor = vec4(1.0);
    if (sceneHas(kSceneVertexColours)) {
        interpolatedColor = corners.color0 + b1 * (corners.color1 - corners.color0) +
                            b2 * (corners.color2 - corners.color0);
    }
    texcoords = interpolatedTexcoords;
    color = interpolatedColor;
}

// Whether a primitive id is a sphere's; else whether it is a plane's (the rest are triangles').
// The scene's features leave out the kinds it lacks.
bool isSphere(int primitive) {
    return sceneHas(kSceneSpheres) &&
           (primitive < scene.counts.x || !sceneHas(kScenePlanes | kSceneTriangles));
}
bool isPlane(int primitive) {
    return sceneHas(kScenePlanes) &&
           (primitive < scene.counts.x + scene.counts.y || !sceneHas(kSceneTriangles));
}

// A primitive's material, and its attributes (kNoAttributes but for some triangles).
int materialOf(int primitive, out int attributes) {
    ivec4 counts = scene.counts;
    attributes = kNoAttributes;
    if (isSphere(primitive)) return sphereAt(primitive).info.x;
    if (isPlane(primitive)) return planeAt(primitive - counts.x).info.x;
    Triangle triangle = triangleAt(primitive - counts.x - counts.y);
    attributes = triangle.info.z;
    return triangle.info.x;
}

// The tests of a primitive's kSurface* bits that this scene's shader performs (layout.h):
// sceneSurfaceTests is a specialization constant, so the others compile to nothing.
int surfaceTestsNeeded(int tests) { return tests & sceneSurfaceTests; }

// A plane's kSurface* bits less those that no plane has (kSceneMaskedPlanes,
// kSceneTranslucentPlanes): a floor that is opaque then costs no test where the BVH's
// primitives need theirs.
int planeTests(int tests) {
    int planesHave = (sceneHas(kSceneMaskedPlanes) ? kSurfaceMasked : 0) |
                     (sceneHas(kSceneTranslucentPlanes) ? kSurfaceTranslucent : 0);
    return tests & planesHave;
}

// --- shading.md §3a, §2a: the base colour at a point of a primitive's surface (w: the coverage
// α before its alphaMode), from its attributes ---
precise vec4 baseColorOf(Material material, int attributes, vec2 barycentrics) {
    precise vec4 texcoords = vec4(0.0);
    precise vec4 color = vec4(1.0);
    if (hasAttributes(attributes)) interpolateAttributes(attributes, barycentrics, texcoords, color);
    return baseColor(material, texcoords, color);
}

// --- shading.md §2a: whether a candidate intersection counts as a hit: not the back of a
// single-sided triangle, nor where a masked surface's α is below its cutoff. `tests` are the
// primitive's kSurface* bits ---
bool surfaceCounts(int primitive, int tests, Ray ray, vec2 barycentrics) {
    tests = surfaceTestsNeeded(tests);
    if ((tests & kSurfaceSingleSided) != 0) {
        Triangle triangle = triangleAt(primitive - scene.counts.x - scene.counts.y);
        precise vec3 v0 = vec3(triangle.vertex0);
        precise vec3 front = cross(vec3(triangle.vertex1) - v0, vec3(triangle.vertex2) - v0);
        if (dot(front, ray.direction) > 0.0) return false;
    }
    if ((tests & kSurfaceMasked) != 0) {
        int attributes;
        Material material = materialAt(materialOf(primitive, attributes));
        if (baseColorOf(material, attributes, barycentrics).w < material.emissive.w) return false;
    }
    return true;
}

// A translucent surface's material as its τ reads it: without textures where no translucent
// material has one (kSceneTranslucentTextures), so that the shadow rays' primitive tests carry
// no texture sampling for an untextured glass (lavapipe runs it at every test, taken or not).
Material translucentMaterial(Material material) {
    if (!sceneHas(kSceneTranslucentTextures)) {
        material.textures = ivec4(kNoTexture);
        material.dataTextures = ivec4(kNoTexture);
    }
    return material;
}

// --- shading.md §4: the light a surface met by a shadow ray lets through,
// τ = (1 - α) + α k_t: nothing unless it is translucent; a glTF material's k_t varies ---
precise vec3 lightThrough(int primitive, int tests, vec2 barycentrics) {
    if ((surfaceTestsNeeded(tests) & kSurfaceTranslucent) == 0) return vec3(0.0);
    int attributes;
    Material material = translucentMaterial(materialAt(materialOf(primitive, attributes)));
    bool metallicRoughness = isMetallicRoughness(material);
    precise float alpha = 1.0;
    precise vec3 transmissive = vec3(material.transmissive);
    if (material.info.y == kAlphaBlend || metallicRoughness) {
        precise vec4 texcoords = vec4(0.0);
        precise vec4 color = vec4(1.0);
        if (hasAttributes(attributes)) {
            interpolateAttributes(attributes, barycentrics, texcoords, color);
        }
        precise vec4 base = baseColor(material, texcoords, color);
        if (material.info.y == kAlphaBlend) alpha = base.w;
        if (metallicRoughness) {
            transmissive = transmittedColor(vec3(base), metallicRoughnessAt(material, texcoords));
        }
    }
    return vec3(1.0 - alpha) + alpha * transmissive;
}

// --- shading.md §4: a shadow ray meets a candidate surface; its τ multiplies `through`
// unless §2a says it is not there. False once no light gets through (at once for an
// opaque surface, as in v1) ---
bool shadowPasses(inout vec3 through, int primitive, int tests, Ray ray, vec2 barycentrics) {
    if (surfaceTestsNeeded(tests) == 0) return false;
    if (!surfaceCounts(primitive, tests, ray, barycentrics)) return true;
    through = through * lightThrough(primitive, tests, barycentrics);
    return any(greaterThan(through, vec3(0.0)));
}

// --- shading.md §2, §2a: closest hit; primitive ids: spheres, then planes, then triangles ---
bool closestHitBruteForce(Ray ray, float tMin, out Hit hit) {
    ivec4 counts = scene.counts;
    hit.primitive = kNoPrimitive;
    precise float t = 0.0;
    precise vec2 none = vec2(0.0);
    for (int i = 0; i < counts.x; ++i) {
        Sphere sphere = sphereAt(i);
        if (intersectSphere(sphere, ray, tMin, t) && (hit.primitive == kNoPrimitive || t < hit.t) &&
            surfaceCounts(i, sphere.info.y, ray, none)) {
            hit.t = t;
            hit.primitive = i;
        }
    }
    for (int i = 0; i < counts.y; ++i) {
        Plane plane = planeAt(i);
        if (intersectPlane(plane, ray, tMin, t) && (hit.primitive == kNoPrimitive || t < hit.t) &&
            surfaceCounts(counts.x + i, planeTests(plane.info.y), ray, none)) {
            hit.t = t;
            hit.primitive = counts.x + i;
        }
    }
    precise vec2 barycentrics = vec2(0.0);
    for (int i = 0; i < counts.z; ++i) {
        Triangle triangle = triangleAt(i);
        if (intersectTriangle(triangle, ray, tMin, t, barycentrics) &&
            (hit.primitive == kNoPrimitive || t < hit.t) &&
            surfaceCounts(counts.x + counts.y + i, triangle.info.w, ray, barycentrics)) {
            hit.t = t;
            hit.primitive = counts.x + counts.y + i;
            hit.barycentrics = barycentrics;
        }
    }
    return hit.primitive != kNoPrimitive;
}

// --- shading.md §4: the product of τ over every surface in (0, tMax), a sphere at both
// roots; 0 at the first opaque one ---
precise vec3 transmittanceBruteForce(Ray ray, float tMax) {
    ivec4 counts = scene.counts;
    precise vec3 through = vec3(1.0);
    precise float t = 0.0;
    precise vec2 none = vec2(0.0);
    for (int i = 0; i < counts.x; ++i) {
        Sphere sphere = sphereAt(i);
        if (intersectSphere(sphere, ray, 0.0, t) && t < tMax) {
            if (!shadowPasses(through, i, sphere.info.y, ray, none)) return vec3(0.0);
            if (intersectSphere(sphere, ray, t, t) && t < tMax &&
                !shadowPasses(through, i, sphere.info.y, ray, none)) {
                return vec3(0.0);
            }
        }
    }
    for (int i = 0; i < counts.y; ++i) {
        Plane plane = planeAt(i);
        if (intersectPlane(plane, ray, 0.0, t) && t < tMax &&
            !shadowPasses(through, counts.x + i, planeTests(plane.info.y), ray, none)) {
            return vec3(0.0);
        }
    }
    precise vec2 barycentrics = vec2(0.0);
    for (int i = 0; i < counts.z; ++i) {
        Triangle triangle = triangleAt(i);
        if (intersectTriangle(triangle, ray, 0.0, t, barycentrics) && t < tMax &&
            !shadowPasses(through, counts.x + counts.y + i, triangle.info.w, ray, barycentrics)) {
            return vec3(0.0);
        }
    }
    return through;
}

// --- shading.md §3b: the tangent T and its sign w at a hit of a normal-mapped triangle, from
// its glTF TANGENTs or else from its corners and the uvs of `set`; false where it has none ---
bool tangentFrame(Triangle triangle, vec2 barycentrics, int set, vec3 N, out vec3 T,
                  out float w) {
    precise float b1 = barycentrics.x;
    precise float b2 = barycentrics.y;
    if ((triangle.info.y & kTriangleTangents) != 0) {
        TriangleTangents corners = triangleTangentsAt(triangle.info.z);
        T = (1.0 - b1 - b2) * vec3(corners.tangent0) + b1 * vec3(corners.tangent1) +
            b2 * vec3(corners.tangent2);
        w = corners.tangent0.w;
        return true;
    }
    if (triangle.info.z == kNoAttributes) return false;  // every uv is (0, 0)
    TriangleAttributes corners = triangleAttributesAt(triangle.info.z);
    precise vec3 v0 = vec3(triangle.vertex0);
    precise vec3 e1 = vec3(triangle.vertex1) - v0;
    precise vec3 e2 = vec3(triangle.vertex2) - v0;
    precise vec2 uv0 = texcoordSet(corners.texcoords0, set);
    precise vec2 d1 = texcoordSet(corners.texcoords1, set) - uv0;
    precise vec2 d2 = texcoordSet(corners.texcoords2, set) - uv0;
    precise float r = d1.x * d2.y - d2.x * d1.y;
    if (!(abs(r) >= kSmallestTangentUvArea)) return false;
    precise vec3 tangent = (e1 * d2.y - e2 * d1.y) / r;
    precise vec3 towardsV = (e2 * d1.x - e1 * d2.x) / r;
    T = tangent;
    w = dot(cross(N, tangent), -towardsV) < 0.0 ? -1.0 : 1.0;
    return true;
}

// --- shading.md §3b: the shading normal N (before the two-sided flip) of a normal-mapped
// triangle, tilted by its material's normal map ---
precise vec3 mappedNormal(Triangle triangle, vec2 barycentrics, vec3 N, vec4 texcoords) {
    Material material = materialAt(triangle.info.x);
    int normalTexture = material.textures.z;
    precise vec3 T;
    precise float w;
    if (!tangentFrame(triangle, barycentrics, textureAt(normalTexture).image.w, N, T, w)) return N;
    precise vec3 projected = T - N * dot(N, T);
    if (!(length(projected) >= kSmallestTangent)) return N;
    precise vec3 tangent = normalize(projected);
    precise vec3 bitangent = w * cross(N, tangent);
    precise float scale = material.ambient.w;
    precise vec3 t = vec3(sampleTexture(normalTexture, texcoords, kTexelsLinear));
    precise vec3 n = (2.0 * t - 1.0) * vec3(scale, scale, 1.0);
    return normalize(n.x * tangent + n.y * bitangent + n.z * N);
}

// --- shading.md §2, §3b: normals (a normal map's too); two-sided — flip both when
// Ng · D > 0 ---
Surface hitSurface(Ray ray, Hit hit) {
    ivec4 counts = scene.counts;
    precise Surface surface;
    surface.position = ray.origin + hit.t * ray.direction;
    surface.texcoords = vec4(0.0);
    surface.color = vec4(1.0);
    if (isSphere(hit.primitive)) {
        Sphere sphere = sphereAt(hit.primitive);
        surface.geometricNormal =
            (surface.position - vec3(sphere.centerRadius)) / sphere.centerRadius.w;
        surface.normal = surface.geometricNormal;
        surface.material = sphere.info.x;
    } else if (isPlane(hit.primitive)) {
        Plane plane = planeAt(hit.primitive - counts.x);
        surface.geometricNormal = normalize(vec3(plane.normal));
        surface.normal = surface.geometricNormal;
        surface.material = plane.info.x;
    } else if (sceneHas(kSceneTriangles)) {
        Triangle triangle = triangleAt(hit.primitive - counts.x - counts.y);
        precise vec3 v0 = vec3(triangle.vertex0);
        surface.geometricNormal =
            normalize(cross(vec3(triangle.vertex1) - v0, vec3(triangle.vertex2) - v0));
        if ((triangle.info.y & kTriangleVertexNormals) != 0) {
            precise float b1 = hit.barycentrics.x;
            precise float b2 = hit.barycentrics.y;
            surface.normal = normalize((1.0 - b1 - b2) * vec3(triangle.normal0) +
                                       b1 * vec3(triangle.normal1) +
                                       b2 * vec3(triangle.normal2));
        } else {
            surface.normal = surface.geometricNormal;
        }
        surface.material = triangle.info.x;
        if (hasAttributes(triangle.info.z)) {
            interpolateAttributes(triangle.info.z, hit.barycentrics, surface.texcoords,
                                  surface.color);
        }
        if (sceneHas(kSceneNormalMaps) && (triangle.info.y & kTriangleNormalMapped) != 0) {
            surface.normal =
                mappedNormal(triangle, hit.barycentrics, surface.normal, surface.texcoords);
        }
    }
    surface.front = !(dot(surface.geometricNormal, ray.direction) > 0.0);
    if (!surface.front) {
        surface.geometricNormal = -surface.geometricNormal;
        surface.normal = -surface.normal;
    }
    return surface;
}

#endif
