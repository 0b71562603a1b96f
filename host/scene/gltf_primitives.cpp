// The triangles of one glTF primitive (§3.7.2.1) from its accessors: positions, unit
// normals and tangents, two texture coordinate sets and vertex colours (with their alpha) per
// corner, in the primitive's index order.
#include "scene/gltf_primitives.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "scene/mesh.h"
#include "scene/scene_files.h"

namespace umbra {
namespace {

// Colours and their alpha are in [0, 1]; a float outside it is clamped.
float unitClamped(double value) {
    return static_cast<float>(std::clamp(value, 0.0, 1.0));
}

}  // namespace

void appendTriangles(const tinygltf::Model& model, const AccessorReader& reader,
                     const tinygltf::Primitive& primitive, int mode, int material,
                     const std::string& name, std::vector<Triangle>& triangles,
                     const VertexPose& pose) {
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end()) return;  // glTF: then it is not rendered
    PrimitiveVertices read;
    read.positions = reader.floats(position->second, 3, "POSITION");
    const std::size_t vertices = read.positions.size() / 3;
    for (double v : read.positions) {
        if (!std::isfinite(v)) reader.fail(name + ": a POSITION is not a finite number");
    }
    const auto normal = primitive.attributes.find("NORMAL");
    if (normal != primitive.attributes.end()) {
        read.normals = reader.floats(normal->second, 3, "NORMAL");
        if (read.normals.size() != read.positions.size()) {
            reader.fail(name + ": NORMAL and POSITION have different counts");
        }
    }
    // TEXCOORD_0 and _1 (float, or normalized unsigned byte/short) and COLOR_0 (RGB, or
    // RGBA whose alpha is coverage, shading.md §2a), one element per vertex like NORMAL.
    const auto perVertex = [&](const std::string& attribute, int components) {
        const auto found = primitive.attributes.find(attribute);
        if (found == primitive.attributes.end()) return std::vector<double>();
        std::vector<double> values = reader.floats(found->second, components, attribute);
        if (values.size() != vertices * static_cast<std::size_t>(components)) {
            reader.fail(name + ": " + attribute + " and POSITION have different counts");
        }
        for (double v : values) {
            if (!std::isfinite(v) || std::fabs(v) > 1e30) {
                reader.fail(name + ": a " + attribute + " value is not a finite number");
            }
        }
        return values;
    };
    std::vector<double> texcoords[kTexCoordSets];
    for (int set = 0; set < kTexCoordSets; ++set) {
        texcoords[set] = perVertex("TEXCOORD_" + std::to_string(set), 2);
    }
    int colorComponents = 0;
    if (const auto color = primitive.attributes.find("COLOR_0");
        color != primitive.attributes.end()) {
        colorComponents = reader.components(color->second, "COLOR_0");
        if (colorComponents != 3 && colorComponents != 4)
            reader.fail(name + ": COLOR_0 must be VEC3 or VEC4");
        // glTF 2.0 §3.7.2.1: float, or normalized unsigned byte or short.
        const tinygltf::Accessor& accessor =
            model.accessors[static_cast<std::size_t>(color->second)];
        const bool normalizedInteger =
            accessor.normalized &&
            (accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
             accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
        if (accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !normalizedInteger) {
            reader.fail(name + ": COLOR_0 must be float or normalized unsigned byte or short");
        }
    }
    const std::vector<double> colors =
        colorComponents ? perVertex("COLOR_0", colorComponents) : std::vector<double>();
    // TANGENT (§3.7.2.1): xyz a unit tangent, w the bitangent's sign; float, or normalized
    // signed byte or short (KHR_mesh_quantization).
    if (const auto tangent = primitive.attributes.find("TANGENT");
        tangent != primitive.attributes.end()) {
        const tinygltf::Accessor& accessor = reader.checkedAccessor(tangent->second, "TANGENT");
        const bool normalizedInteger =
            accessor.normalized && (accessor.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
                                    accessor.componentType == TINYGLTF_COMPONENT_TYPE_SHORT);
        if (accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !normalizedInteger) {
            reader.fail(name + ": TANGENT must be float or normalized signed byte or short");
        }
        read.tangents = perVertex("TANGENT", 4);
    }
    if (pose) {
        pose(read);
        if (read.positions.size() != 3 * vertices ||
            (!read.normals.empty() && read.normals.size() != 3 * vertices) ||
            (!read.tangents.empty() && read.tangents.size() != 4 * vertices) ||
            (!read.mirrored.empty() && read.mirrored.size() != vertices)) {
            reader.fail(name + ": the pose changed the vertex count");
        }
        for (double v : read.positions) {
            if (!(std::fabs(v) <= std::numeric_limits<float>::max())) {
                reader.fail(name + ": a skinned or morphed POSITION is out of float range");
            }
        }
    }
    const std::vector<double>& positions = read.positions;
    const std::vector<double>& normals = read.normals;
    const std::vector<double>& tangents = read.tangents;
    std::vector<std::uint32_t> order;
    if (primitive.indices >= 0) {
        order = reader.indices(primitive.indices);
        for (std::uint32_t i : order) {
            if (i >= vertices) {
                reader.fail(name + ": index " + std::to_string(i) + " is past its " +
                            std::to_string(vertices) + " vertices");
            }
        }
    } else {
        order.resize(vertices);
        for (std::size_t i = 0; i < vertices; ++i) order[i] = static_cast<std::uint32_t>(i);
    }
    const auto corner = [&](std::uint32_t i) {
        return vec3(static_cast<float>(positions[3 * i]), static_cast<float>(positions[3 * i + 1]),
                    static_cast<float>(positions[3 * i + 2]));
    };
    const auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        const std::uint32_t ids[3] = {a, b, c};
        Triangle t;
        t.vertices[0] = corner(a);
        t.vertices[1] = corner(b);
        t.vertices[2] = corner(c);
        t.material = material;
        if (!normals.empty()) {
            std::array<vec3, 3> n;
            bool usable = true;
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3 v(normals[3 * ids[k]], normals[3 * ids[k] + 1],
                                   normals[3 * ids[k] + 2]);
                const double length = glm::length(v);
                if (!(length > 0.0) || !std::isfinite(length))
                    usable = false;
                else
                    n[static_cast<std::size_t>(k)] = vec3(v / length);
            }
            if (usable) t.normals = n;
        }
        if (!tangents.empty()) {
            std::array<vec4, 3> tangent;
            bool usable = true;
            for (int k = 0; k < 3; ++k) {
                const double* at = &tangents[4 * ids[k]];
                const glm::dvec3 v(at[0], at[1], at[2]);
                const double length = glm::length(v);
                if (!(length > 0.0) || !std::isfinite(length)) {
                    usable = false;
                } else {
                    // §3.7.2.1: w is the bitangent's sign, +1 or -1.
                    tangent[static_cast<std::size_t>(k)] =
                        vec4(vec3(v / length), at[3] < 0.0 ? -1.0f : 1.0f);
                }
            }
            // Without a usable tangent a normal map derives one (shading.md §3b).
            if (usable) t.tangents = tangent;
        }
        for (int set = 0; set < kTexCoordSets; ++set) {
            if (texcoords[set].empty()) continue;
            std::array<glm::vec2, 3> uv;
            for (int k = 0; k < 3; ++k) {
                uv[static_cast<std::size_t>(k)] =
                    glm::vec2(static_cast<float>(texcoords[set][2 * ids[k]]),
                              static_cast<float>(texcoords[set][2 * ids[k] + 1]));
            }
            t.texcoords[set] = uv;
        }
        if (!colors.empty()) {
            const auto stride = static_cast<std::size_t>(colorComponents);
            std::array<vec3, 3> rgb;
            std::array<float, 3> alpha{};
            for (int k = 0; k < 3; ++k) {
                const std::size_t at = stride * ids[k];
                // Colours are in [0, 1]; a float outside it is clamped.
                rgb[static_cast<std::size_t>(k)] =
                    vec3(unitClamped(colors[at]), unitClamped(colors[at + 1]),
                         unitClamped(colors[at + 2]));
                if (stride == 4) alpha[static_cast<std::size_t>(k)] = unitClamped(colors[at + 3]);
            }
            t.colors = rgb;
            if (stride == 4) t.alphas = alpha;  // VEC3: no alpha, which reads as 1
        }
        if (!read.mirrored.empty() &&
            int(read.mirrored[a]) + int(read.mirrored[b]) + int(read.mirrored[c]) >= 2) {
            reverseWinding(t);  // as transformMesh does for a mirroring node (mesh.h)
        }
        triangles.push_back(t);
    };
    const std::size_t n = order.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        for (std::size_t i = 0; i + 2 < n; i += 3) emit(order[i], order[i + 1], order[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        // glTF 2.0 §3.7.2.1: odd triangles swap their last two corners.
        for (std::size_t i = 0; i + 2 < n; ++i) {
            if (i % 2 == 0)
                emit(order[i], order[i + 1], order[i + 2]);
            else
                emit(order[i], order[i + 2], order[i + 1]);
        }
    } else {
        for (std::size_t i = 1; i + 1 < n; ++i) emit(order[i], order[i + 1], order[0]);
    }
    if (triangles.size() > kMaxModelTriangles)
        reader.fail("the model has more than 2^26 triangles");
}

}  // namespace umbra
