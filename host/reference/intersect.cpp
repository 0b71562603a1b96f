// Mirrors shaders/intersect.glsl
#include "reference/intersect.h"

#include "pack/pack.h"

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
    if (abs(determinant) < gpu::kTriangleParallelLimit) return false;
    const float inverse = 1.0f / determinant;
    const vec3 s = ray.origin - v0;
    const float b1 = dot(s, p) * inverse;
    if (b1 < 0.0f || b1 > 1.0f) return false;
    const vec3 q = cross(s, edge1);
    const float b2 = dot(ray.direction, q) * inverse;
    if (b2 < 0.0f || b1 + b2 > 1.0f) return false;
    const float candidate = dot(edge2, q) * inverse;
    if (candidate > tMin) {
        t = candidate;
        barycentrics = vec2(b1, b2);
        return true;
    }
    return false;
}

// --- shading.md §2: closest hit; primitive ids: spheres, then planes, then triangles ---
bool closestHitBruteForce(const PackedScene& scene, const Ray& ray, float tMin, Hit& hit) {
    const ivec4 counts = scene.uniforms.counts;
    hit.primitive = gpu::kNoPrimitive;
    float t = 0.0f;
    for (int i = 0; i < counts.x; ++i) {
        if (intersectSphere(scene.spheres[i], ray, tMin, t) &&
            (hit.primitive == gpu::kNoPrimitive || t < hit.t)) {
            hit.t = t;
            hit.primitive = i;
        }
    }
    for (int i = 0; i < counts.y; ++i) {
        if (intersectPlane(scene.planes[i], ray, tMin, t) &&
            (hit.primitive == gpu::kNoPrimitive || t < hit.t)) {
            hit.t = t;
            hit.primitive = counts.x + i;
        }
    }
    vec2 barycentrics(0.0f);
    for (int i = 0; i < counts.z; ++i) {
        if (intersectTriangle(scene.triangles[i], ray, tMin, t, barycentrics) &&
            (hit.primitive == gpu::kNoPrimitive || t < hit.t)) {
            hit.t = t;
            hit.primitive = counts.x + counts.y + i;
            hit.barycentrics = barycentrics;
        }
    }
    return hit.primitive != gpu::kNoPrimitive;
}

// --- shading.md §4: any hit in (0, tMax) blocks the light; stop at the first ---
bool occludedBruteForce(const PackedScene& scene, const Ray& ray, float tMax) {
    const ivec4 counts = scene.uniforms.counts;
    float t = 0.0f;
    for (int i = 0; i < counts.x; ++i) {
        if (intersectSphere(scene.spheres[i], ray, 0.0f, t) && t < tMax) return true;
    }
    for (int i = 0; i < counts.y; ++i) {
        if (intersectPlane(scene.planes[i], ray, 0.0f, t) && t < tMax) return true;
    }
    vec2 barycentrics(0.0f);
    for (int i = 0; i < counts.z; ++i) {
        if (intersectTriangle(scene.triangles[i], ray, 0.0f, t, barycentrics) && t < tMax) {
            return true;
        }
    }
    return false;
}

// --- shading.md §2: normals; two-sided — flip both when Ng · D > 0 ---
Surface hitSurface(const PackedScene& scene, const Ray& ray, const Hit& hit) {
    const ivec4 counts = scene.uniforms.counts;
    Surface surface;
    surface.position = ray.origin + hit.t * ray.direction;
    surface.texcoords = vec4(0.0f);
    surface.color = vec3(1.0f);
    if (hit.primitive < counts.x) {
        const Sphere sphere = scene.spheres[hit.primitive];
        surface.geometricNormal =
            (surface.position - vec3(sphere.centerRadius)) / sphere.centerRadius.w;
        surface.normal = surface.geometricNormal;
        surface.material = sphere.info.x;
    } else if (hit.primitive < counts.x + counts.y) {
        const Plane plane = scene.planes[hit.primitive - counts.x];
        surface.geometricNormal = normalize(vec3(plane.normal));
        surface.normal = surface.geometricNormal;
        surface.material = plane.info.x;
    } else {
        const Triangle triangle = scene.triangles[hit.primitive - counts.x - counts.y];
        const vec3 v0 = vec3(triangle.vertex0);
        surface.geometricNormal =
            normalize(cross(vec3(triangle.vertex1) - v0, vec3(triangle.vertex2) - v0));
        if (triangle.info.y == 1) {
            const float b1 = hit.barycentrics.x;
            const float b2 = hit.barycentrics.y;
            surface.normal = normalize((1.0f - b1 - b2) * vec3(triangle.normal0) +
                                       b1 * vec3(triangle.normal1) + b2 * vec3(triangle.normal2));
        } else {
            surface.normal = surface.geometricNormal;
        }
        surface.material = triangle.info.x;
        if (triangle.info.z != gpu::kNoAttributes) {
            // shading.md §3a: interpolated with the barycentrics, like the normals.
            const TriangleAttributes attributes = scene.triangleAttributes[triangle.info.z];
            const float b1 = hit.barycentrics.x;
            const float b2 = hit.barycentrics.y;
            const float b0 = 1.0f - b1 - b2;
            surface.texcoords = b0 * attributes.texcoords0 + b1 * attributes.texcoords1 +
                                b2 * attributes.texcoords2;
            surface.color = b0 * vec3(attributes.color0) + b1 * vec3(attributes.color1) +
                            b2 * vec3(attributes.color2);
        }
    }
    if (dot(surface.geometricNormal, ray.direction) > 0.0f) {
        surface.geometricNormal = -surface.geometricNormal;
        surface.normal = -surface.normal;
    }
    return surface;
}

}  // namespace umbra::reference
