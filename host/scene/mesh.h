#pragma once
// A triangle mesh read from a model file (OBJ or glTF), before it joins a Scene:
// its own materials, its triangles, and the transform a scene gives it (scene-format.md
// `mesh` objects).
#include <array>
#include <optional>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>

#include "scene/scene.h"

namespace umbra {

struct Mesh {
    std::vector<Material> materials;  // their textures index `textures`
    std::vector<TextureImage> images;
    std::vector<Texture> textures;    // Texture::image indexes `images`
    std::vector<Triangle> triangles;  // Triangle::material indexes `materials`
};

// scene-format.md: `transform` of a mesh object.
struct MeshTransform {
    vec3 translate{0.0f, 0.0f, 0.0f};
    vec3 rotate{0.0f, 0.0f, 0.0f};  // Euler degrees about the fixed x, then y, then z axes
    vec3 scale{1.0f, 1.0f, 1.0f};   // no component 0
};

// translate * Rz * Ry * Rx * scale. Multiples of 90 degrees rotate exactly.
glm::dmat4 transformMatrix(const MeshTransform& transform);

// Moves the mesh by `matrix`: positions by it, normals by its inverse transpose, tangents'
// xyz by its upper 3x3 (each normalized); a negative determinant swaps two corners of every
// triangle so that the front stays the counter-clockwise side, and negates each tangent's w
// so that the bitangent w·cross(N, T) is the mirror image of the one before. False, and the
// mesh unchanged, when a vertex would leave float range.
bool transformMesh(Mesh& mesh, const glm::dmat4& matrix);

// Swaps corners 1 and 2 with all they carry: the other side becomes the front.
void reverseWinding(Triangle& triangle);

// Appends the mesh's triangles to the scene, with its materials, textures and images after
// the scene's; or, with `material` (an index into scene.materials), every triangle in that
// one, and the mesh's own materials and textures left out.
void addMesh(Scene& scene, const Mesh& mesh, std::optional<int> material = std::nullopt);

}  // namespace umbra
