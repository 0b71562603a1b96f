#include "scene/mesh.h"

#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace umbra {
namespace {

// Exact at multiples of 90 degrees, so that a box turned by 90 stays axis-aligned.
std::pair<double, double> sinCosDegrees(double degrees) {
    const double reduced = std::fmod(degrees, 360.0);
    const double quarters = reduced / 90.0;
    if (quarters == std::trunc(quarters)) {
        constexpr double kSin[] = {0.0, 1.0, 0.0, -1.0};
        const int quarter = (static_cast<int>(quarters) % 4 + 4) % 4;
        return {kSin[quarter], kSin[(quarter + 1) % 4]};
    }
    const double radians = reduced * (std::acos(-1.0) / 180.0);
    return {std::sin(radians), std::cos(radians)};
}

bool inFloatRange(const glm::dvec3& v) {
    constexpr double kMax = std::numeric_limits<float>::max();
    return std::fabs(v.x) <= kMax && std::fabs(v.y) <= kMax && std::fabs(v.z) <= kMax;
}

}  // namespace

glm::dmat4 transformMatrix(const MeshTransform& transform) {
    // glm's matrices are built from columns.
    const auto [sx, cx] = sinCosDegrees(transform.rotate.x);
    const auto [sy, cy] = sinCosDegrees(transform.rotate.y);
    const auto [sz, cz] = sinCosDegrees(transform.rotate.z);
    const glm::dmat3 rx({1.0, 0.0, 0.0}, {0.0, cx, sx}, {0.0, -sx, cx});
    const glm::dmat3 ry({cy, 0.0, -sy}, {0.0, 1.0, 0.0}, {sy, 0.0, cy});
    const glm::dmat3 rz({cz, sz, 0.0}, {-sz, cz, 0.0}, {0.0, 0.0, 1.0});
    const glm::dvec3 s(transform.scale);
    const glm::dmat3 scale({s.x, 0.0, 0.0}, {0.0, s.y, 0.0}, {0.0, 0.0, s.z});

    // scene-format.md: scale, then rotate (x, then y, then z), then translate.
    glm::dmat4 matrix(rz * ry * rx * scale);
    matrix[3] = glm::dvec4(glm::dvec3(transform.translate), 1.0);
    return matrix;
}

bool transformMesh(Mesh& mesh, const glm::dmat4& matrix) {
    const glm::dmat3 linear(matrix);
    const glm::dvec3 translate(matrix[3]);
    const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(linear));
    const bool mirrored = glm::determinant(linear) < 0.0;

    std::vector<Triangle> moved = mesh.triangles;
    for (Triangle& triangle : moved) {
        for (vec3& vertex : triangle.vertices) {
            const glm::dvec3 position = linear * glm::dvec3(vertex) + translate;
            if (!inFloatRange(position)) return false;
            vertex = vec3(position);
        }
        if (triangle.normals) {
            for (vec3& normal : *triangle.normals) {
                // In double a normal cannot overflow here, and its direction is what counts.
                const glm::dvec3 n = normalMatrix * glm::dvec3(normal);
                const double length = glm::length(n);
                normal = length > 0.0 ? vec3(n / length) : normal;
            }
        }
        if (triangle.tangents) {
            for (vec4& tangent : *triangle.tangents) {
                // A tangent lies in the surface: it moves as a direction, by the matrix itself.
                const glm::dvec3 t = linear * glm::dvec3(vec3(tangent));
                const double length = glm::length(t);
                if (length > 0.0) tangent = vec4(vec3(t / length), tangent.w);
                // Mirrored, B = w cross(N, T) (shading.md §3b) must stay the image of the
                // bitangent: cross(M^-T N, M T) turns the other way, so w does too.
                if (mirrored) tangent.w = -tangent.w;
            }
        }
    }
    if (mirrored) {
        // Mirroring turns counter-clockwise into clockwise: swap corners 1 and 2 back.
        for (Triangle& triangle : moved) reverseWinding(triangle);
    }
    mesh.triangles = std::move(moved);
    return true;
}

void reverseWinding(Triangle& triangle) {
    std::swap(triangle.vertices[1], triangle.vertices[2]);
    if (triangle.normals) std::swap((*triangle.normals)[1], (*triangle.normals)[2]);
    for (auto& set : triangle.texcoords) {
        if (set) std::swap((*set)[1], (*set)[2]);
    }
    if (triangle.colors) std::swap((*triangle.colors)[1], (*triangle.colors)[2]);
    if (triangle.alphas) std::swap((*triangle.alphas)[1], (*triangle.alphas)[2]);
    if (triangle.tangents) std::swap((*triangle.tangents)[1], (*triangle.tangents)[2]);
}

void addMesh(Scene& scene, const Mesh& mesh, std::optional<int> material) {
    const int offset = static_cast<int>(scene.materials.size());
    if (!material) {
        const int textureOffset = static_cast<int>(scene.textures.size());
        const int imageOffset = static_cast<int>(scene.images.size());
        for (Material m : mesh.materials) {
            for (TextureReference* reference : textureReferences(m)) {
                if (reference->used()) reference->texture += textureOffset;
            }
            scene.materials.push_back(m);
        }
        for (Texture texture : mesh.textures) {
            texture.image += imageOffset;
            scene.textures.push_back(texture);
        }
        scene.images.insert(scene.images.end(), mesh.images.begin(), mesh.images.end());
    }
    scene.triangles.reserve(scene.triangles.size() + mesh.triangles.size());
    for (Triangle triangle : mesh.triangles) {
        triangle.material = material ? *material : triangle.material + offset;
        scene.triangles.push_back(triangle);
    }
}

}  // namespace umbra
