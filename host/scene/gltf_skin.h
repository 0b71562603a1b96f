#pragma once
// glTF 2.0 morph targets (§3.7.2.2) and skins (§3.7.3) on the host: the vertices of one
// primitive moved into the pose of the scene graph before they become triangles (README
// "Skins, morph targets and animation").
#include <functional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "scene/gltf_accessors.h"
#include "scene/gltf_primitives.h"
#include "scene/tinygltf.h"

namespace umbra {

// Adds weight_i × target_i to the POSITION, NORMAL and TANGENT (xyz; w stays) of `vertices`,
// for each morph target of `primitive` (`weights` has one per target). Normals and tangents
// move only where the primitive has them. Each target's accessors are checked (VEC3, one
// element per vertex, finite) whatever its weight. `name` names the primitive in messages.
void applyMorphTargets(const AccessorReader& reader, const tinygltf::Primitive& primitive,
                       const std::vector<double>& weights, const std::string& name,
                       PrimitiveVertices& vertices);

// The joint matrices of skin `index`: per joint, its node's world transform (from `world`)
// times its inverse bind matrix (identity when the skin has none). Checks the skin, its
// joint nodes and its inverseBindMatrices (MAT4 float, at least one per joint, finite).
std::vector<glm::dmat4> jointMatrices(const tinygltf::Model& model, const AccessorReader& reader,
                                      int index, const std::function<glm::dmat4(int)>& world);

// Skins `vertices` of `primitive` with `joints` (from jointMatrices): each vertex by
// S = Σ w_k J[j_k] over its JOINTS_n / WEIGHTS_n sets, its weights first scaled to sum to 1
// (all zero: weight 1 on its first joint); positions by S, normals by S's inverse transpose,
// tangents by S (w negated where S mirrors, as mesh.h's transformMesh does), and the
// mirroring vertices marked. JOINTS_n are VEC4 unsigned byte or short, each below the joint
// count; WEIGHTS_n VEC4 float or normalized unsigned byte or short, finite and not negative,
// as many as the JOINTS_n and POSITION.
void applySkin(const AccessorReader& reader, const tinygltf::Primitive& primitive,
               const std::vector<glm::dmat4>& joints, int skin, const std::string& name,
               PrimitiveVertices& vertices);

}  // namespace umbra
