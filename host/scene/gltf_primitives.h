#pragma once
// glTF 2.0 primitives (§3.7.2.1) as umbra triangles.
#include <functional>
#include <string>
#include <vector>

#include "scene/gltf_accessors.h"
#include "scene/scene.h"
#include "scene/tinygltf.h"

namespace umbra {

// The vertices of one primitive as read, before they become triangles: what morph targets
// and skins move (gltf_skin.h).
struct PrimitiveVertices {
    std::vector<double> positions;  // x y z per vertex
    std::vector<double> normals;    // x y z per vertex, or none
    std::vector<double> tangents;   // x y z w per vertex, or none
    // Per vertex, whether the skin matrix that moved it mirrors (negative determinant); none
    // when nothing did. A triangle with two or three such corners has its winding reversed.
    std::vector<bool> mirrored;
};

// Moves the vertices of a primitive into their pose; it may not change their count.
using VertexPose = std::function<void(PrimitiveVertices&)>;

// Appends to `triangles` those of `primitive`, whose `mode` is TRIANGLES, TRIANGLE_STRIP or
// TRIANGLE_FAN, each of `material`; none when it has no POSITION. Every attribute and index
// is checked against the others; `name` ("mesh 2 primitive 0") names it in messages.
// `pose`, when given, moves the vertices after they are read and checked.
void appendTriangles(const tinygltf::Model& model, const AccessorReader& reader,
                     const tinygltf::Primitive& primitive, int mode, int material,
                     const std::string& name, std::vector<Triangle>& triangles,
                     const VertexPose& pose = {});

}  // namespace umbra
