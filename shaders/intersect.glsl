// Mirrors host/reference/intersect.cpp
#ifndef UMBRA_INTERSECT_GLSL
#define UMBRA_INTERSECT_GLSL

#include "layout.h"

// Reads the scene through what raytrace.comp declares: `scene`, sphereAt, planeAt,
// triangleAt and triangleAttributesAt.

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
    int material;
    vec4 texcoords;  // shading.md §3a: xy = set 0, zw = set 1
    vec3 color;      // Cv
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
    if (abs(determinant) < kTriangleParallelLimit) return false;
    precise float inverse = 1.0 / determinant;
    precise vec3 s = ray.origin - v0;
    precise float b1 = dot(s, p) * inverse;
    if (b1 < 0.0 || b1 > 1.0) return false;
    precise vec3 q = cross(s, edge1);
    precise float b2 = dot(ray.direction, q) * inverse;
    if (b2 < 0.0 || b1 + b2 > 1.0) return false;
    precise float candidate = dot(edge2, q) * inverse;
    if (candidate > tMin) {
        t = candidate;
        barycentrics = vec2(b1, b2);
        return true;
    }
    return false;
}

// --- shading.md §2: closest hit; primitive ids: spheres, then planes, then triangles ---
bool closestHitBruteForce(Ray ray, float tMin, out Hit hit) {
    ivec4 counts = scene.counts;
    hit.primitive = kNoPrimitive;
    precise float t = 0.0;
    for (int i = 0; i < counts.x; ++i) {
        if (intersectSphere(sphereAt(i), ray, tMin, t) &&
            (hit.primitive == kNoPrimitive || t < hit.t)) {
            hit.t = t;
            hit.primitive = i;
        }
    }
    for (int i = 0; i < counts.y; ++i) {
        if (intersectPlane(planeAt(i), ray, tMin, t) &&
            (hit.primitive == kNoPrimitive || t < hit.t)) {
            hit.t = t;
            hit.primitive = counts.x + i;
        }
    }
    precise vec2 barycentrics = vec2(0.0);
    for (int i = 0; i < counts.z; ++i) {
        if (intersectTriangle(triangleAt(i), ray, tMin, t, barycentrics) &&
            (hit.primitive == kNoPrimitive || t < hit.t)) {
            hit.t = t;
            hit.primitive = counts.x + counts.y + i;
            hit.barycentrics = barycentrics;
        }
    }
    return hit.primitive != kNoPrimitive;
}

// --- shading.md §4: any hit in (0, tMax) blocks the light; stop at the first ---
bool occludedBruteForce(Ray ray, float tMax) {
    ivec4 counts = scene.counts;
    precise float t = 0.0;
    for (int i = 0; i < counts.x; ++i) {
        if (intersectSphere(sphereAt(i), ray, 0.0, t) && t < tMax) return true;
    }
    for (int i = 0; i < counts.y; ++i) {
        if (intersectPlane(planeAt(i), ray, 0.0, t) && t < tMax) return true;
    }
    precise vec2 barycentrics = vec2(0.0);
    for (int i = 0; i < counts.z; ++i) {
        if (intersectTriangle(triangleAt(i), ray, 0.0, t, barycentrics) && t < tMax) {
            return true;
        }
    }
    return false;
}

// --- shading.md §2: normals; two-sided — flip both when Ng · D > 0 ---
Surface hitSurface(Ray ray, Hit hit) {
    ivec4 counts = scene.counts;
    precise Surface surface;
    surface.position = ray.origin + hit.t * ray.direction;
    surface.texcoords = vec4(0.0);
    surface.color = vec3(1.0);
    if (hit.primitive < counts.x) {
        Sphere sphere = sphereAt(hit.primitive);
        surface.geometricNormal =
            (surface.position - vec3(sphere.centerRadius)) / sphere.centerRadius.w;
        surface.normal = surface.geometricNormal;
        surface.material = sphere.info.x;
    } else if (hit.primitive < counts.x + counts.y) {
        Plane plane = planeAt(hit.primitive - counts.x);
        surface.geometricNormal = normalize(vec3(plane.normal));
        surface.normal = surface.geometricNormal;
        surface.material = plane.info.x;
    } else {
        Triangle triangle = triangleAt(hit.primitive - counts.x - counts.y);
        precise vec3 v0 = vec3(triangle.vertex0);
        surface.geometricNormal =
            normalize(cross(vec3(triangle.vertex1) - v0, vec3(triangle.vertex2) - v0));
        if (triangle.info.y == 1) {
            precise float b1 = hit.barycentrics.x;
            precise float b2 = hit.barycentrics.y;
            surface.normal = normalize((1.0 - b1 - b2) * vec3(triangle.normal0) +
                                       b1 * vec3(triangle.normal1) +
                                       b2 * vec3(triangle.normal2));
        } else {
            surface.normal = surface.geometricNormal;
        }
        surface.material = triangle.info.x;
        if (triangle.info.z != kNoAttributes) {
            // shading.md §3a: interpolated with the barycentrics, like the normals.
            TriangleAttributes attributes = triangleAttributesAt(triangle.info.z);
            precise float b1 = hit.barycentrics.x;
            precise float b2 = hit.barycentrics.y;
            precise float b0 = 1.0 - b1 - b2;
            surface.texcoords = b0 * attributes.texcoords0 + b1 * attributes.texcoords1 +
                                b2 * attributes.texcoords2;
            surface.color = b0 * vec3(attributes.color0) + b1 * vec3(attributes.color1) +
                            b2 * vec3(attributes.color2);
        }
    }
    if (dot(surface.geometricNormal, ray.direction) > 0.0) {
        surface.geometricNormal = -surface.geometricNormal;
        surface.normal = -surface.normal;
    }
    return surface;
}

#endif
