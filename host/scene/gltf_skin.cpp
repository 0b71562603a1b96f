// Morph targets and skinning (glTF 2.0 §3.7.2.2, §3.7.3) in double precision, on the vertices
// of one primitive, with every accessor checked against the vertex and joint counts before
// it is used.
#include "scene/gltf_skin.h"

#include <cmath>
#include <cstdint>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace umbra {

void applyMorphTargets(const AccessorReader& reader, const tinygltf::Primitive& primitive,
                       const std::vector<double>& weights, const std::string& name,
                       PrimitiveVertices& vertices) {
    const std::size_t count = vertices.positions.size() / 3;
    for (std::size_t t = 0; t < primitive.targets.size(); ++t) {
        const double weight = t < weights.size() ? weights[t] : 0.0;
        const std::string targetName = "morph target " + std::to_string(t);
        // The displacements of one attribute, or none when the target does not move it.
        const auto displacements = [&](const char* attribute) {
            const auto found = primitive.targets[t].find(attribute);
            if (found == primitive.targets[t].end()) return std::vector<double>();
            std::vector<double> values =
                reader.floats(found->second, 3, targetName + " " + attribute);
            if (values.size() != 3 * count) {
                reader.fail(name + ": " + targetName + " " + attribute +
                            " and POSITION have different counts (" +
                            std::to_string(values.size() / 3) + " and " + std::to_string(count) +
                            ")");
            }
            for (double v : values) {
                if (!std::isfinite(v)) {
                    reader.fail(name + ": a " + targetName + " " + attribute +
                                " value is not a finite number");
                }
            }
            return values;
        };
        const std::vector<double> positions = displacements("POSITION");
        const std::vector<double> normals = displacements("NORMAL");
        const std::vector<double> tangents = displacements("TANGENT");
        if (weight == 0.0) continue;
        for (std::size_t i = 0; i < positions.size(); ++i)
            vertices.positions[i] += weight * positions[i];
        if (!vertices.normals.empty()) {
            for (std::size_t i = 0; i < normals.size(); ++i)
                vertices.normals[i] += weight * normals[i];
        }
        if (!vertices.tangents.empty()) {
            for (std::size_t v = 0; v < tangents.size() / 3; ++v) {
                for (std::size_t k = 0; k < 3; ++k)
                    vertices.tangents[4 * v + k] += weight * tangents[3 * v + k];
            }
        }
    }
}

std::vector<glm::dmat4> jointMatrices(const tinygltf::Model& model, const AccessorReader& reader,
                                      int index, const std::function<glm::dmat4(int)>& world) {
    const tinygltf::Skin& skin = model.skins[static_cast<std::size_t>(index)];
    const std::string name = "skin " + std::to_string(index);
    if (skin.joints.empty()) reader.fail(name + " has no joints");
    for (int joint : skin.joints) {
        if (joint < 0 || static_cast<std::size_t>(joint) >= model.nodes.size()) {
            reader.fail(name + " names joint node " + std::to_string(joint) +
                        ", but the file has " + std::to_string(model.nodes.size()) + " nodes");
        }
    }
    std::vector<double> inverseBind;
    if (skin.inverseBindMatrices >= 0) {
        const std::string what = name + " inverseBindMatrices";
        const tinygltf::Accessor& accessor = reader.checkedAccessor(skin.inverseBindMatrices, what);
        if (accessor.type != TINYGLTF_TYPE_MAT4 ||
            accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) {
            reader.fail(what + " must be MAT4 of float");
        }
        // §5.28: at least one matrix per joint; checked before anything is read.
        if (accessor.count < skin.joints.size()) {
            reader.fail(what + " has " + std::to_string(accessor.count) +
                        (accessor.count == 1 ? " matrix" : " matrices") + " for " +
                        std::to_string(skin.joints.size()) + " joints");
        }
        inverseBind = reader.floats(skin.inverseBindMatrices, 16, what);
        for (double v : inverseBind) {
            if (!std::isfinite(v)) reader.fail(what + ": a value is not a finite number");
        }
    }
    std::vector<glm::dmat4> joints;
    joints.reserve(skin.joints.size());
    for (std::size_t j = 0; j < skin.joints.size(); ++j) {
        glm::dmat4 bind(1.0);
        if (!inverseBind.empty()) {
            for (int c = 0; c < 4; ++c) {
                for (int r = 0; r < 4; ++r)
                    bind[c][r] = inverseBind[16 * j + static_cast<std::size_t>(4 * c + r)];
            }
        }
        joints.push_back(world(skin.joints[j]) * bind);
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 4; ++r) {
                if (!std::isfinite(joints.back()[c][r]))
                    reader.fail(name + ": the matrix of joint " + std::to_string(j) +
                                " is not finite");
            }
        }
    }
    return joints;
}

void applySkin(const AccessorReader& reader, const tinygltf::Primitive& primitive,
               const std::vector<glm::dmat4>& joints, int skin, const std::string& name,
               PrimitiveVertices& vertices) {
    const std::size_t count = vertices.positions.size() / 3;
    const auto has = [&](const std::string& attribute) {
        return primitive.attributes.count(attribute) > 0;
    };
    if (!has("JOINTS_0") || !has("WEIGHTS_0")) {
        reader.fail(name + " is skinned (skin " + std::to_string(skin) +
                    ") but has no JOINTS_0 and WEIGHTS_0");
    }
    // Each set's joints and weights, 4 per vertex.
    std::vector<std::pair<std::vector<double>, std::vector<double>>> sets;
    for (int set = 0;; ++set) {
        const std::string jointsName = "JOINTS_" + std::to_string(set);
        const std::string weightsName = "WEIGHTS_" + std::to_string(set);
        if (!has(jointsName) && !has(weightsName)) break;
        if (!has(jointsName) || !has(weightsName)) {
            reader.fail(name + ": " + (has(jointsName) ? jointsName : weightsName) + " has no " +
                        (has(jointsName) ? weightsName : jointsName));
        }
        // §3.7.3.1: joints are unsigned byte or short; weights float or normalized ones.
        const int jointsIndex = primitive.attributes.at(jointsName);
        const int weightsIndex = primitive.attributes.at(weightsName);
        const tinygltf::Accessor& jointsAccessor = reader.checkedAccessor(jointsIndex, jointsName);
        if (jointsAccessor.normalized ||
            (jointsAccessor.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
             jointsAccessor.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)) {
            reader.fail(name + ": " + jointsName + " must be unsigned byte or short");
        }
        const tinygltf::Accessor& weightsAccessor =
            reader.checkedAccessor(weightsIndex, weightsName);
        const bool normalizedInteger =
            weightsAccessor.normalized &&
            (weightsAccessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
             weightsAccessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
        if (weightsAccessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !normalizedInteger) {
            reader.fail(name + ": " + weightsName +
                        " must be float or normalized unsigned byte or short");
        }
        if (jointsAccessor.count != count) {
            reader.fail(name + ": " + jointsName + " and POSITION have different counts (" +
                        std::to_string(jointsAccessor.count) + " and " + std::to_string(count) +
                        ")");
        }
        if (weightsAccessor.count != jointsAccessor.count) {
            reader.fail(name + ": " + weightsName + " and " + jointsName +
                        " have different counts (" + std::to_string(weightsAccessor.count) +
                        " and " + std::to_string(jointsAccessor.count) + ")");
        }
        std::vector<double> jointIds = reader.floats(jointsIndex, 4, jointsName);
        std::vector<double> weights = reader.floats(weightsIndex, 4, weightsName);
        for (std::size_t i = 0; i < jointIds.size(); ++i) {
            if (jointIds[i] >= static_cast<double>(joints.size())) {
                reader.fail(name + ": " + jointsName + " names joint " +
                            std::to_string(static_cast<std::uint64_t>(jointIds[i])) +
                            ", but skin " + std::to_string(skin) + " has " +
                            std::to_string(joints.size()) + " joints");
            }
            if (!(weights[i] >= 0.0) || !std::isfinite(weights[i])) {
                reader.fail(name + ": a " + weightsName + " value is negative or not finite");
            }
        }
        sets.emplace_back(std::move(jointIds), std::move(weights));
    }
    vertices.mirrored.assign(count, false);
    for (std::size_t v = 0; v < count; ++v) {
        glm::dmat4 blend(0.0);
        double total = 0.0;
        for (const auto& [jointIds, weights] : sets) {
            for (std::size_t k = 4 * v; k < 4 * v + 4; ++k) {
                if (weights[k] == 0.0) continue;
                blend += weights[k] * joints[static_cast<std::size_t>(jointIds[k])];
                total += weights[k];
            }
        }
        // Weights should sum to 1 (§3.7.3.1); quantized ones come close. Like common viewers,
        // umbra scales them to 1, and binds a vertex of no weight to its first joint.
        const glm::dmat4 s =
            total > 0.0 ? blend / total : joints[static_cast<std::size_t>(sets[0].first[4 * v])];
        const glm::dvec4 p =
            s * glm::dvec4(vertices.positions[3 * v], vertices.positions[3 * v + 1],
                           vertices.positions[3 * v + 2], 1.0);
        for (int k = 0; k < 3; ++k) vertices.positions[3 * v + static_cast<std::size_t>(k)] = p[k];
        const glm::dmat3 linear(s);
        const double determinant = glm::determinant(linear);
        vertices.mirrored[v] = determinant < 0.0;
        if (!vertices.normals.empty()) {
            double* n = &vertices.normals[3 * v];
            // A singular S flattens the surface: the normal becomes 0, and the face normal is
            // used (gltf_primitives.cpp).
            const glm::dvec3 moved =
                determinant != 0.0 && std::isfinite(determinant)
                    ? glm::transpose(glm::inverse(linear)) * glm::dvec3(n[0], n[1], n[2])
                    : glm::dvec3(0.0);
            for (int k = 0; k < 3; ++k) n[k] = moved[k];
        }
        if (!vertices.tangents.empty()) {
            double* t = &vertices.tangents[4 * v];
            const glm::dvec3 moved = linear * glm::dvec3(t[0], t[1], t[2]);
            for (int k = 0; k < 3; ++k) t[k] = moved[k];
            if (determinant < 0.0) t[3] = -t[3];
        }
    }
}

}  // namespace umbra
