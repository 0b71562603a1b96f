#include "scene/procedural_mesh.h"

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

namespace umbra {

namespace {

constexpr float kPi = 3.14159265358979f;

// The bumpy surface at polar angle theta, azimuth phi.
vec3 surfacePoint(float theta, float phi, vec3 center, float radius) {
    const vec3 direction(std::sin(theta) * std::cos(phi), std::cos(theta),
                         std::sin(theta) * std::sin(phi));
    const float bumps = 0.08f * std::sin(7.0f * theta) * std::sin(5.0f * phi) +
                        0.03f * std::sin(23.0f * theta + 1.0f) * std::sin(19.0f * phi);
    return center + radius * (1.0f + bumps) * direction;
}

}  // namespace

IndexedMesh bumpySphere(int triangles, vec3 center, float radius) {
    // A rings x segments grid makes 2 * rings * segments triangles, with segments = 2 rings.
    const int rings = std::max(2, int(std::lround(std::sqrt(triangles / 4.0))));
    const int segments = 2 * rings;
    IndexedMesh mesh;
    for (int i = 0; i <= rings; ++i) {
        for (int j = 0; j <= segments; ++j) {
            const float theta = kPi * float(i) / float(rings);
            const float phi = 2.0f * kPi * float(j) / float(segments);
            mesh.points.push_back(surfacePoint(theta, phi, center, radius));
            // The normal from the surface's own partial derivatives, by finite differences.
            const float h = 1e-3f;
            const vec3 dTheta = surfacePoint(theta + h, phi, center, radius) -
                                surfacePoint(theta - h, phi, center, radius);
            const vec3 dPhi = surfacePoint(theta, phi + h, center, radius) -
                              surfacePoint(theta, phi - h, center, radius);
            vec3 normal = glm::cross(dPhi, dTheta);
            if (glm::dot(normal, normal) < 1e-20f) normal = mesh.points.back() - center;  // the poles
            mesh.normals.push_back(glm::normalize(normal));
        }
    }
    const auto at = [segments](int i, int j) { return i * (segments + 1) + j; };
    for (int i = 0; i < rings; ++i) {
        for (int j = 0; j < segments; ++j) {
            // Counter-clockwise seen from outside.
            mesh.triangles.emplace_back(at(i, j), at(i, j + 1), at(i + 1, j));
            mesh.triangles.emplace_back(at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
        }
    }
    return mesh;
}

void addBumpySphere(Scene& scene, int triangles, vec3 center, float radius, int material) {
    const IndexedMesh mesh = bumpySphere(triangles, center, radius);
    for (const glm::ivec3& t : mesh.triangles) {
        scene.triangles.push_back(
            {{mesh.points[t.x], mesh.points[t.y], mesh.points[t.z]},
             std::array{mesh.normals[t.x], mesh.normals[t.y], mesh.normals[t.z]}, material});
    }
}

}  // namespace umbra
