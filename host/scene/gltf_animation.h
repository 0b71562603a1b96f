#pragma once
// glTF 2.0 animations (§3.11, Appendix C): one animation's channels sampled at one moment,
// giving the node transforms and morph weights that the scene graph, skins and morph
// targets then use (README "Skins, morph targets and animation").
#include <cstddef>
#include <optional>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "scene/gltf_accessors.h"
#include "scene/tinygltf.h"

namespace umbra {

enum class Interpolation { Step, Linear, CubicSpline };

// The value at `time` of keyframes at `times` (strictly increasing) with `width` numbers
// each in `values` (for CubicSpline three groups of `width` per key: in-tangent, value,
// out-tangent). Before the first key the first value, after the last the last. With
// `rotation` (width 4, quaternions x y z w) Linear is the spherical interpolation along the
// shorter arc, and every result is normalized.
std::vector<double> sampleKeys(const std::vector<double>& times, const std::vector<double>& values,
                               std::size_t width, Interpolation interpolation, double time,
                               bool rotation);

// What an animation sets on one node at one moment; absent: the node's own value.
struct AnimatedNode {
    std::optional<glm::dvec3> translation;
    std::optional<glm::dquat> rotation;  // normalized
    std::optional<glm::dvec3> scale;
    std::optional<std::vector<double>> weights;  // one per morph target of the node's mesh
};

// Animation `index` of the model at `time` seconds: per node (model.nodes.size() entries),
// what the channels that target it set. Channels without a target node are ignored (glTF
// 2.0 §5.12); later channels of the same target win. Every sampler, channel and node index,
// the accessors' types and counts and the key times are checked first: an InputError
// "<file>: animation 0 channel 2: ...". `time` must be finite.
std::vector<AnimatedNode> sampleAnimation(const tinygltf::Model& model,
                                          const AccessorReader& reader, int index, double time);

}  // namespace umbra
