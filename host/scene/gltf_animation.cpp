// Animation samplers (glTF 2.0 §3.11, Appendix C) read from their accessors, every index and
// count checked against the model first, and evaluated at one time.
#include "scene/gltf_animation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "scene/scene_files.h"

namespace umbra {
namespace {

enum class Path { Translation, Rotation, Scale, Weights };

// The spherical interpolation of unit quaternions a and b at s, along the shorter arc
// (Appendix C: q and -q are the same rotation).
glm::dvec4 slerp(glm::dvec4 a, glm::dvec4 b, double s) {
    double cosine = glm::dot(a, b);
    if (cosine < 0.0) {
        b = -b;
        cosine = -cosine;
    }
    if (cosine > 1.0 - 1e-12) return a + s * (b - a);  // nearly equal: sin θ would vanish
    const double angle = std::acos(cosine);
    return (std::sin((1.0 - s) * angle) * a + std::sin(s * angle) * b) / std::sin(angle);
}

glm::dvec4 normalizedOr(const glm::dvec4& q, const glm::dvec4& fallback) {
    const double length = glm::length(q);
    return length > 0.0 && std::isfinite(length) ? q / length : fallback;
}

}  // namespace

std::vector<double> sampleKeys(const std::vector<double>& times, const std::vector<double>& values,
                               std::size_t width, Interpolation interpolation, double time,
                               bool rotation) {
    const bool cubic = interpolation == Interpolation::CubicSpline;
    const std::size_t perKey = cubic ? 3 * width : width;
    const std::size_t keys = times.size();
    // The value of key k (the middle of a cubic triplet).
    const auto value = [&](std::size_t k, std::size_t i) {
        return values[k * perKey + (cubic ? width : 0) + i];
    };
    std::vector<double> result(width, 0.0);
    if (keys == 0 || values.size() < keys * perKey) return result;
    std::size_t k = 0;
    double s = 0.0;  // from key k to key k + 1
    if (time >= times[keys - 1]) {
        k = keys - 1;
    } else if (time > times[0]) {
        k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), time) -
                                     times.begin()) -
            1;
        s = (time - times[k]) / (times[k + 1] - times[k]);
    }
    if (s == 0.0 || interpolation == Interpolation::Step) {
        for (std::size_t i = 0; i < width; ++i) result[i] = value(k, i);
    } else if (interpolation == Interpolation::Linear && rotation && width == 4) {
        const glm::dvec4 identity(0.0, 0.0, 0.0, 1.0);
        const glm::dvec4 a =
            normalizedOr(glm::dvec4(value(k, 0), value(k, 1), value(k, 2), value(k, 3)), identity);
        const glm::dvec4 b = normalizedOr(
            glm::dvec4(value(k + 1, 0), value(k + 1, 1), value(k + 1, 2), value(k + 1, 3)),
            identity);
        const glm::dvec4 q = slerp(a, b, s);
        for (std::size_t i = 0; i < 4; ++i) result[i] = q[static_cast<glm::length_t>(i)];
    } else if (interpolation == Interpolation::Linear) {
        for (std::size_t i = 0; i < width; ++i)
            result[i] = value(k, i) + s * (value(k + 1, i) - value(k, i));
    } else {
        // Appendix C: the Hermite spline between v_k and v_k+1 with the out-tangent b_k of key
        // k and the in-tangent a_k+1 of key k + 1, both scaled by the key interval.
        const double interval = times[k + 1] - times[k];
        const double s2 = s * s;
        const double s3 = s2 * s;
        const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        const double h10 = s3 - 2.0 * s2 + s;
        const double h01 = -2.0 * s3 + 3.0 * s2;
        const double h11 = s3 - s2;
        for (std::size_t i = 0; i < width; ++i) {
            const double outTangent = values[k * perKey + 2 * width + i];
            const double inTangent = values[(k + 1) * perKey + i];
            result[i] = h00 * value(k, i) + h10 * interval * outTangent + h01 * value(k + 1, i) +
                        h11 * interval * inTangent;
        }
    }
    if (rotation && width == 4) {
        const glm::dvec4 q = normalizedOr(glm::dvec4(result[0], result[1], result[2], result[3]),
                                          glm::dvec4(0.0, 0.0, 0.0, 1.0));
        for (std::size_t i = 0; i < 4; ++i) result[i] = q[static_cast<glm::length_t>(i)];
    }
    return result;
}

std::vector<AnimatedNode> sampleAnimation(const tinygltf::Model& model,
                                          const AccessorReader& reader, int index, double time) {
    if (index < 0 || static_cast<std::size_t>(index) >= model.animations.size()) {
        reader.fail("animation " + std::to_string(index) + " is not in the file (it has " +
                    std::to_string(model.animations.size()) + ")");
    }
    if (!std::isfinite(time)) reader.fail("the animation time must be a finite number");
    const tinygltf::Animation& animation = model.animations[static_cast<std::size_t>(index)];
    std::vector<AnimatedNode> nodes(model.nodes.size());
    for (std::size_t c = 0; c < animation.channels.size(); ++c) {
        const tinygltf::AnimationChannel& channel = animation.channels[c];
        const std::string name =
            "animation " + std::to_string(index) + " channel " + std::to_string(c);
        const auto fail = [&](const std::string& what) { reader.fail(name + ": " + what); };
        // §5.12: a channel without a node (one for an extension) is not for umbra.
        if (channel.target_node == -1) continue;
        if (channel.target_node < 0 ||
            static_cast<std::size_t>(channel.target_node) >= model.nodes.size()) {
            fail("targets node " + std::to_string(channel.target_node) + ", but the file has " +
                 std::to_string(model.nodes.size()));
        }
        const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(channel.target_node)];
        const std::string nodeName = "node " + std::to_string(channel.target_node);
        Path path = Path::Translation;
        std::size_t width = 3;
        if (channel.target_path == "translation") {
            path = Path::Translation;
        } else if (channel.target_path == "rotation") {
            path = Path::Rotation;
            width = 4;
        } else if (channel.target_path == "scale") {
            path = Path::Scale;
        } else if (channel.target_path == "weights") {
            path = Path::Weights;
            // One weight per morph target of the node's mesh (§3.7.2.2: every primitive has
            // the same targets).
            const bool hasMesh =
                node.mesh >= 0 && static_cast<std::size_t>(node.mesh) < model.meshes.size();
            const auto& primitives =
                hasMesh ? model.meshes[static_cast<std::size_t>(node.mesh)].primitives
                        : std::vector<tinygltf::Primitive>();
            width = primitives.empty() ? 0 : primitives[0].targets.size();
            if (width == 0) {
                fail("animates the weights of " + nodeName + ", which has no morph targets");
            }
        } else {
            fail("has an unknown target path " + quotedText(channel.target_path));
        }
        // §5.25: a node that is animated has translation, rotation and scale, not a matrix.
        if (path != Path::Weights && !node.matrix.empty()) {
            fail("animates " + nodeName + ", which has a matrix (an animated node must have " +
                 "translation, rotation and scale instead)");
        }
        if (channel.sampler < 0 ||
            static_cast<std::size_t>(channel.sampler) >= animation.samplers.size()) {
            fail("names sampler " + std::to_string(channel.sampler) + ", but the animation has " +
                 std::to_string(animation.samplers.size()));
        }
        const tinygltf::AnimationSampler& sampler =
            animation.samplers[static_cast<std::size_t>(channel.sampler)];
        const std::string samplerName =
            "animation " + std::to_string(index) + " sampler " + std::to_string(channel.sampler);
        const auto failSampler = [&](const std::string& what) {
            reader.fail(samplerName + ": " + what);
        };
        Interpolation interpolation = Interpolation::Linear;
        if (sampler.interpolation == "STEP") {
            interpolation = Interpolation::Step;
        } else if (sampler.interpolation == "CUBICSPLINE") {
            interpolation = Interpolation::CubicSpline;
        } else if (sampler.interpolation != "LINEAR") {
            failSampler("unknown interpolation " + quotedText(sampler.interpolation));
        }

        // §5.23: the input is float seconds, time[0] >= 0 and strictly increasing.
        const tinygltf::Accessor& input =
            reader.checkedAccessor(sampler.input, samplerName + " input");
        if (input.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || input.normalized)
            failSampler("the input must be float");
        const std::vector<double> times = reader.floats(sampler.input, 1, samplerName + " input");
        if (times.empty()) failSampler("the input has no keys");
        for (std::size_t k = 0; k < times.size(); ++k) {
            if (!std::isfinite(times[k])) failSampler("an input time is not a finite number");
            if (k == 0 && times[k] < 0.0) failSampler("the first input time is negative");
            if (k > 0 && !(times[k] > times[k - 1])) {
                failSampler("the input times are not increasing (key " + std::to_string(k) +
                            " is not after key " + std::to_string(k - 1) + ")");
            }
        }

        // The output: per key one value (three for CUBICSPLINE) of `width` numbers; rotations
        // and weights may be normalized integers (§5.23).
        const tinygltf::Accessor& output =
            reader.checkedAccessor(sampler.output, samplerName + " output");
        const bool normalizedInteger = output.normalized &&
                                       output.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT &&
                                       output.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        if (output.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT &&
            !(normalizedInteger && (path == Path::Rotation || path == Path::Weights))) {
            failSampler(path == Path::Rotation || path == Path::Weights
                            ? "the output must be float or normalized byte or short"
                            : "the output must be float");
        }
        const int components = path == Path::Weights ? 1 : static_cast<int>(width);
        const std::size_t perKey = (interpolation == Interpolation::CubicSpline ? 3 : 1) *
                                   (path == Path::Weights ? width : 1);
        if (output.count != times.size() * perKey) {
            failSampler("the output has " + std::to_string(output.count) + " elements, not " +
                        std::to_string(times.size() * perKey) + " (" +
                        std::to_string(times.size()) + " keys)");
        }
        const std::vector<double> values =
            reader.floats(sampler.output, components, samplerName + " output");
        for (double v : values) {
            if (!std::isfinite(v)) failSampler("an output value is not a finite number");
        }

        const std::vector<double> at =
            sampleKeys(times, values, width, interpolation, time, path == Path::Rotation);
        AnimatedNode& target = nodes[static_cast<std::size_t>(channel.target_node)];
        switch (path) {
            case Path::Translation:
                target.translation = glm::dvec3(at[0], at[1], at[2]);
                break;
            case Path::Rotation:
                target.rotation = glm::dquat(at[3], at[0], at[1], at[2]);
                break;
            case Path::Scale:
                target.scale = glm::dvec3(at[0], at[1], at[2]);
                break;
            case Path::Weights:
                target.weights = at;
                break;
        }
    }
    return nodes;
}

}  // namespace umbra
