// The scene graph of a glTF 2.0 model (§3.5): nodes and their transforms (posed by an
// animation when one is sampled), meshes and their primitives' materials, skins and morph
// targets, KHR_lights_punctual lights and the chosen camera, every index checked before it
// is followed (README "Meshes").
#include "scene/gltf_scene.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "scene/framing.h"
#include "scene/gltf_accessors.h"
#include "scene/gltf_animation.h"
#include "scene/gltf_materials.h"
#include "scene/gltf_primitives.h"
#include "scene/gltf_skin.h"
#include "scene/scene_files.h"

namespace umbra {
namespace {

// A bound on node instances: a file may reuse a subtree many times.
constexpr std::size_t kMaxNodeInstances = std::size_t{1} << 20;
// A bound on the depth of the node hierarchy (README "Limits"): the scene is visited
// recursively, and a joint's world transform walks up to its root.
constexpr std::size_t kMaxNodeDepth = 1024;

// ---- The scene graph ----------------------------------------------------------------------

class Loader {
public:
    Loader(const tinygltf::Model& model, const std::string& fileName, const Warnings& warn,
           const ImageFileReader& readImageFile, const GltfOptions& options)
        : model(model),
          fileName(fileName),
          warn(warn),
          readImageFile(readImageFile),
          options(options),
          reader(model, fileName) {}

    GltfModel load() {
        readMaterials(model, fileName, warn, readImageFile, result.mesh);
        sampleTheAnimation();
        if (model.scenes.empty()) {
            if (options.scene || options.camera) reader.fail(chosen() + ": the file has no scenes");
            // No scene: nothing is to be rendered (glTF 2.0 §3.5.1 allows it).
            return std::move(result);
        }
        int sceneIndex = model.defaultScene;
        if (sceneIndex < 0) sceneIndex = 0;
        if (options.scene) {
            sceneIndex = *options.scene;
            if (sceneIndex < 0 || static_cast<std::size_t>(sceneIndex) >= model.scenes.size()) {
                reader.fail("--scene " + std::to_string(sceneIndex) + ": the file has " +
                            counted(model.scenes.size(), "scene") + " (0 to " +
                            std::to_string(model.scenes.size() - 1) + ")");
            }
        }
        if (static_cast<std::size_t>(sceneIndex) >= model.scenes.size()) {
            reader.fail("scene " + std::to_string(sceneIndex) + " is not in the file (it has " +
                        std::to_string(model.scenes.size()) + ")");
        }
        onPath.assign(model.nodes.size(), false);
        locals.assign(model.nodes.size(), std::nullopt);
        for (int root : model.scenes[static_cast<std::size_t>(sceneIndex)].nodes) {
            visit(root, glm::dmat4(1.0), "scene " + std::to_string(sceneIndex), 1);
        }
        chooseCamera(sceneIndex);
        if (needsDefaultMaterial) {
            result.mesh.materials.push_back(defaultGltfMaterial());
            const int index = static_cast<int>(result.mesh.materials.size()) - 1;
            for (Triangle& t : result.mesh.triangles) {
                if (t.material < 0) t.material = index;
            }
        }
        return std::move(result);
    }

private:
    static std::string counted(std::size_t n, const std::string& noun) {
        return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
    }

    // The flag of a choice the file cannot meet, for its message.
    std::string chosen() const {
        return options.scene ? "--scene " + std::to_string(*options.scene)
                             : "--camera " + std::to_string(options.camera.value_or(0));
    }

    // README "Skins, morph targets and animation": with a time, what the chosen animation
    // sets on each node; without, nothing (the static pose).
    void sampleTheAnimation() {
        if (!options.time) return;
        const int index = options.animation.value_or(0);
        if (index < 0 || static_cast<std::size_t>(index) >= model.animations.size()) {
            reader.fail("--animation " + std::to_string(index) + ": the file has " +
                        counted(model.animations.size(), "animation") +
                        (model.animations.empty()
                             ? ""
                             : " (0 to " + std::to_string(model.animations.size() - 1) + ")"));
        }
        animated = sampleAnimation(model, reader, index, *options.time);
    }

    // cli.md --camera: the N-th camera the scene meets, depth first; by default the first.
    void chooseCamera(int sceneIndex) {
        const auto wanted = static_cast<std::size_t>(std::max(0, options.camera.value_or(0)));
        if (options.camera && (*options.camera < 0 || wanted >= metCameras.size())) {
            reader.fail("--camera " + std::to_string(*options.camera) + ": scene " +
                        std::to_string(sceneIndex) + " has " +
                        counted(metCameras.size(), "camera") +
                        (metCameras.empty()
                             ? ""
                             : " (0 to " + std::to_string(metCameras.size() - 1) + ")"));
        }
        if (wanted < metCameras.size()) {
            const MetCamera& met = metCameras[wanted];
            result.camera = camera(met.index, met.world, met.node);
        }
    }

    // The node's local transform, with what the sampled animation sets in place of its own
    // translation, rotation or scale; each node's is made once.
    const glm::dmat4& localOf(int index, const std::string& name) {
        auto& local = locals[static_cast<std::size_t>(index)];
        if (!local) {
            const AnimatedNode* pose =
                animated.empty() ? nullptr : &animated[static_cast<std::size_t>(index)];
            local = localMatrix(model.nodes[static_cast<std::size_t>(index)], name, pose);
        }
        return *local;
    }

    glm::dmat4 localMatrix(const tinygltf::Node& node, const std::string& name,
                           const AnimatedNode* pose) const {
        const auto finite = [](const std::vector<double>& v) {
            return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
        };
        if (!finite(node.matrix) || !finite(node.translation) || !finite(node.rotation) ||
            !finite(node.scale)) {
            reader.fail(name + " has a transform that is not finite");
        }
        if (!node.matrix.empty()) {
            // sampleAnimation refuses a channel that moves a node with a matrix.
            if (node.matrix.size() != 16) reader.fail(name + ": matrix must have 16 numbers");
            glm::dmat4 m(1.0);
            for (int c = 0; c < 4; ++c) {
                for (int r = 0; r < 4; ++r)
                    m[c][r] = node.matrix[static_cast<std::size_t>(c * 4 + r)];
            }
            return m;
        }
        glm::dmat4 t(1.0);
        if (!node.translation.empty() && node.translation.size() != 3)
            reader.fail(name + ": translation must have 3 numbers");
        if (pose && pose->translation) {
            t[3] = glm::dvec4(*pose->translation, 1.0);
        } else if (!node.translation.empty()) {
            t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
        }
        glm::dmat4 r(1.0);
        if (!node.rotation.empty() && node.rotation.size() != 4)
            reader.fail(name + ": rotation must have 4 numbers");
        if (pose && pose->rotation) {
            r = glm::mat4_cast(*pose->rotation);
        } else if (!node.rotation.empty()) {
            glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
            const double length = glm::length(q);
            if (length > 0.0) q = q / length;
            r = glm::mat4_cast(q);
        }
        glm::dmat4 s(1.0);
        if (!node.scale.empty() && node.scale.size() != 3)
            reader.fail(name + ": scale must have 3 numbers");
        if (pose && pose->scale) {
            s[0][0] = pose->scale->x;
            s[1][1] = pose->scale->y;
            s[2][2] = pose->scale->z;
        } else if (!node.scale.empty()) {
            s[0][0] = node.scale[0];
            s[1][1] = node.scale[1];
            s[2][2] = node.scale[2];
        }
        return t * r * s;
    }

    void visit(int index, const glm::dmat4& parent, const std::string& from, std::size_t depth) {
        if (index < 0 || static_cast<std::size_t>(index) >= model.nodes.size()) {
            reader.fail(from + " names node " + std::to_string(index) + ", but the file has " +
                        std::to_string(model.nodes.size()));
        }
        const auto i = static_cast<std::size_t>(index);
        const std::string name = "node " + std::to_string(index);
        if (onPath[i]) reader.fail(name + " is its own ancestor (a cycle in the node hierarchy)");
        if (depth > kMaxNodeDepth) failTooDeep(index);
        if (++instances > kMaxNodeInstances) {
            reader.fail("the node hierarchy has more than 2^20 node instances");
        }
        const tinygltf::Node& node = model.nodes[i];
        const glm::dmat4 world = parent * localOf(index, name);
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 4; ++r) {
                if (!std::isfinite(world[c][r]))
                    reader.fail(name + ": its world transform is not finite");
            }
        }
        if (node.mesh >= 0) addMesh(node.mesh, world, name, index);
        if (node.mesh < -1 ||
            (node.mesh >= 0 && static_cast<std::size_t>(node.mesh) >= model.meshes.size()))
            reader.fail(name + " names mesh " + std::to_string(node.mesh) + ", not in the file");
        if (node.camera >= 0) {
            if (static_cast<std::size_t>(node.camera) >= model.cameras.size()) {
                reader.fail(name + " names camera " + std::to_string(node.camera) +
                            ", but the file has " + std::to_string(model.cameras.size()));
            }
            metCameras.push_back({node.camera, world, name});
        }
        const auto light = node.extensions.find("KHR_lights_punctual");
        if (light != node.extensions.end() && light->second.Has("light")) {
            const tinygltf::Value& value = light->second.Get("light");
            if (!value.IsNumber())
                reader.fail(name + ": KHR_lights_punctual light must be a number");
            addLight(value.GetNumberAsInt(), world, name);
        }
        onPath[i] = true;
        for (int child : node.children) visit(child, world, name, depth + 1);
        onPath[i] = false;
    }

    [[noreturn]] void failTooDeep(int index) const {
        reader.fail("node " + std::to_string(index) + " is more than " +
                    std::to_string(kMaxNodeDepth) + " nodes deep in the node hierarchy");
    }

    static vec3 origin(const glm::dmat4& world) { return vec3(glm::dvec3(world[3])); }
    static vec3 forward(const glm::dmat4& world) {
        const glm::dvec3 d = glm::dmat3(world) * glm::dvec3(0.0, 0.0, -1.0);
        const double length = glm::length(d);
        return length > 0.0 ? vec3(d / length) : vec3(0.0f, 0.0f, -1.0f);
    }

    Camera camera(int index, const glm::dmat4& world, const std::string& name) const {
        if (static_cast<std::size_t>(index) >= model.cameras.size()) {
            reader.fail(name + " names camera " + std::to_string(index) + ", but the file has " +
                        std::to_string(model.cameras.size()));
        }
        const tinygltf::Camera& c = model.cameras[static_cast<std::size_t>(index)];
        Camera camera;
        camera.position = origin(world);
        camera.target = camera.position + forward(world);
        const glm::dvec3 up = glm::dmat3(world) * glm::dvec3(0.0, 1.0, 0.0);
        camera.up = glm::length(up) > 0.0 ? vec3(glm::normalize(up)) : vec3(0.0f, 1.0f, 0.0f);
        double aspect = 0.0;
        const std::string cameraName = "camera " + std::to_string(index);
        if (c.type == "orthographic") {
            const double ymag = std::fabs(c.orthographic.ymag);
            if (!(ymag > 0.0) || !std::isfinite(ymag))
                reader.fail(cameraName + ": ymag must not be 0");
            camera.projection = Projection::Orthographic;
            camera.orthoHeight = static_cast<float>(2.0 * ymag);
            const double xmag = std::fabs(c.orthographic.xmag);
            if (xmag > 0.0 && std::isfinite(xmag)) aspect = xmag / ymag;
        } else {
            const double yfov = c.perspective.yfov;
            if (!(yfov > 0.0 && yfov < std::acos(-1.0))) {
                reader.fail(cameraName + ": yfov must be between 0 and pi");
            }
            camera.fov = static_cast<float>(yfov * 180.0 / std::acos(-1.0));
            if (c.perspective.aspectRatio > 0.0 && std::isfinite(c.perspective.aspectRatio))
                aspect = c.perspective.aspectRatio;
        }
        camera.width = 640;
        if (aspect > 0.0) {
            camera.height = static_cast<int>(
                std::clamp(std::round(640.0 / aspect), 1.0, static_cast<double>(kMaxImageSize)));
        } else {
            camera.height = 480;
        }
        return camera;
    }

    void addLight(int index, const glm::dmat4& world, const std::string& name) {
        if (index < 0 || static_cast<std::size_t>(index) >= model.lights.size()) {
            reader.fail(name + " names light " + std::to_string(index) + ", but the file has " +
                        std::to_string(model.lights.size()));
        }
        const tinygltf::Light& l = model.lights[static_cast<std::size_t>(index)];
        const std::string lightName = "light " + std::to_string(index);
        Light light;
        if (l.type == "point") {
            light.type = LightType::Point;
        } else if (l.type == "spot") {
            light.type = LightType::Spot;
        } else if (l.type == "directional") {
            light.type = LightType::Directional;
        } else {
            reader.fail(lightName + " has an unknown type " + quotedText(l.type));
        }
        // shading.md §8: D_L = S_L = C * I / pi, I in candela (point, spot) or lux
        // (directional).
        const double intensity = std::isfinite(l.intensity) ? std::max(0.0, l.intensity) : 1.0;
        const double scale = intensity / std::acos(-1.0);
        const vec3 colour(static_cast<float>(std::max(0.0, numberOr(l.color, 0, 1.0)) * scale),
                          static_cast<float>(std::max(0.0, numberOr(l.color, 1, 1.0)) * scale),
                          static_cast<float>(std::max(0.0, numberOr(l.color, 2, 1.0)) * scale));
        light.diffuse = colour;
        light.specular = colour;
        light.position = origin(world);
        light.direction = forward(world);
        if (light.type != LightType::Directional) {
            light.attenuation = {0.0f, 0.0f, 1.0f};  // shading.md §3
            if (l.range > 0.0 && std::isfinite(l.range)) light.range = static_cast<float>(l.range);
        }
        if (light.type == LightType::Spot) {
            const double kHalfPi = std::acos(-1.0) / 2.0;
            const double inner = l.spot.innerConeAngle;
            const double outer = l.spot.outerConeAngle;
            if (!(inner >= 0.0 && inner < outer && outer <= kHalfPi)) {
                reader.fail(lightName +
                            ": spot cone angles must satisfy 0 <= inner < outer <= pi/2");
            }
            light.innerAngle = static_cast<float>(inner * 180.0 / std::acos(-1.0));
            light.outerAngle = static_cast<float>(outer * 180.0 / std::acos(-1.0));
        }
        if (result.lights.size() >= kMaxLights) reader.fail(name + ": " + kTooManyLights);
        result.lights.push_back(light);
    }

    // The world transform of node `index` wherever it is (a joint need not be below the
    // skinned node, nor in the scene): its parents' local transforms composed from its root.
    glm::dmat4 worldOf(int index) {
        if (parents.empty()) {
            // -1: a root; -2: a child of two nodes, which glTF forbids (§3.5.3).
            parents.assign(model.nodes.size(), -1);
            for (std::size_t p = 0; p < model.nodes.size(); ++p) {
                for (int child : model.nodes[p].children) {
                    if (child < 0 || static_cast<std::size_t>(child) >= model.nodes.size()) {
                        reader.fail("node " + std::to_string(p) + " names node " +
                                    std::to_string(child) + ", but the file has " +
                                    std::to_string(model.nodes.size()));
                    }
                    int& parent = parents[static_cast<std::size_t>(child)];
                    const int self = static_cast<int>(p);
                    parent = parent == -1 || parent == self ? self : -2;
                }
            }
        }
        std::vector<int> chain;  // index, its parent, ..., its root
        for (int node = index; node != -1; node = parents[static_cast<std::size_t>(node)]) {
            if (node == -2) {
                reader.fail("node " + std::to_string(chain.back()) +
                            " has more than one parent, so a joint above it has no one world "
                            "transform");
            }
            if (chain.size() >= model.nodes.size()) {
                reader.fail("node " + std::to_string(index) +
                            " is its own ancestor (a cycle in the node hierarchy)");
            }
            if (chain.size() >= kMaxNodeDepth) failTooDeep(index);
            chain.push_back(node);
        }
        glm::dmat4 world(1.0);
        for (auto node = chain.rbegin(); node != chain.rend(); ++node)
            world = world * localOf(*node, "node " + std::to_string(*node));
        return world;
    }

    // The morph weights of node `node`'s instance of mesh `index` (§3.7.2.2): the sampled
    // animation's, else the node's, else the mesh's, else zeros; one per target.
    std::vector<double> morphWeights(int node, int index, const std::string& name) const {
        const tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(index)];
        const std::size_t targets = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
        const std::string meshName = "mesh " + std::to_string(index);
        for (std::size_t p = 1; p < mesh.primitives.size(); ++p) {
            if (mesh.primitives[p].targets.size() != targets) {
                reader.fail(meshName + ": its primitives have different numbers of morph targets");
            }
        }
        const auto& own = model.nodes[static_cast<std::size_t>(node)].weights;
        std::vector<double> weights(targets, 0.0);
        std::string from;
        if (!animated.empty() && animated[static_cast<std::size_t>(node)].weights) {
            weights = *animated[static_cast<std::size_t>(node)].weights;
            from = "the animation";
        } else if (!own.empty()) {
            weights = own;
            from = name;
        } else if (!mesh.weights.empty()) {
            weights = mesh.weights;
            from = meshName;
        }
        if (weights.size() != targets) {
            reader.fail(from + " gives " + counted(weights.size(), "weight") + ", but " +
                        meshName + " has " + counted(targets, "morph target"));
        }
        for (double w : weights) {
            if (!std::isfinite(w)) reader.fail(from + ": a morph weight is not a finite number");
        }
        return weights;
    }

    void addMesh(int index, const glm::dmat4& world, const std::string& name, int node) {
        if (static_cast<std::size_t>(index) >= model.meshes.size()) {
            reader.fail(name + " names mesh " + std::to_string(index) + ", but the file has " +
                        std::to_string(model.meshes.size()));
        }
        const std::string meshName = "mesh " + std::to_string(index);
        // §3.7.3: a skinned mesh is placed by its joints alone; its node's transform is ignored.
        const int skin = model.nodes[static_cast<std::size_t>(node)].skin;
        std::vector<glm::dmat4> joints;
        if (skin >= 0) {
            if (static_cast<std::size_t>(skin) >= model.skins.size()) {
                reader.fail(name + " names skin " + std::to_string(skin) + ", but the file has " +
                            std::to_string(model.skins.size()));
            }
            joints =
                jointMatrices(model, reader, skin, [this](int joint) { return worldOf(joint); });
        } else if (skin < -1) {
            reader.fail(name + " names skin " + std::to_string(skin) + ", not in the file");
        }
        const std::vector<double> weights = morphWeights(node, index, name);
        Mesh part;
        const auto& primitives = model.meshes[static_cast<std::size_t>(index)].primitives;
        for (std::size_t p = 0; p < primitives.size(); ++p) {
            const std::string primitiveName = meshName + " primitive " + std::to_string(p);
            const tinygltf::Primitive& primitive = primitives[p];
            VertexPose pose;
            if (!primitive.targets.empty() || skin >= 0) {
                pose = [&](PrimitiveVertices& vertices) {
                    // §3.7.2.2: morph targets first, then the skin.
                    applyMorphTargets(reader, primitive, weights, primitiveName, vertices);
                    if (skin >= 0)
                        applySkin(reader, primitive, joints, skin, primitiveName, vertices);
                };
            }
            addPrimitive(primitive, part, primitiveName, pose);
        }
        const glm::dmat4 placed = skin >= 0 ? glm::dmat4(1.0) : world;
        if (glm::determinant(glm::dmat3(placed)) == 0.0) return;  // scaled to nothing: unseen
        if (!transformMesh(part, placed)) {
            reader.fail(name + " moves a vertex of " + meshName + " out of float range");
        }
        if (result.mesh.triangles.size() + part.triangles.size() > kMaxModelTriangles) {
            reader.fail("the model has more than 2^26 triangles");
        }
        result.mesh.triangles.insert(result.mesh.triangles.end(), part.triangles.begin(),
                                     part.triangles.end());
    }

    void addPrimitive(const tinygltf::Primitive& primitive, Mesh& part, const std::string& name,
                      const VertexPose& pose) {
        int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            mode != TINYGLTF_MODE_TRIANGLE_FAN) {
            if (mode < 0 || mode > 6)
                reader.fail(name + " has an unknown mode " + std::to_string(mode));
            if (!warnedModes) {
                warn(fileName +
                     ": skipping point and line primitives (only triangles are rendered)");
            }
            warnedModes = true;
            return;
        }
        int material = -1;
        if (primitive.material >= 0) {
            if (static_cast<std::size_t>(primitive.material) >= model.materials.size()) {
                reader.fail(name + " names material " + std::to_string(primitive.material) +
                            ", but the file has " + std::to_string(model.materials.size()));
            }
            material = primitive.material;
        } else {
            needsDefaultMaterial = true;
        }
        appendTriangles(model, reader, primitive, mode, material, name, part.triangles, pose);
        if (!warnedMorphAttributes && primitive.attributes.count("POSITION")) {
            for (const auto& target : primitive.targets) {
                for (const auto& [attribute, accessor] : target) {
                    if (attribute == "POSITION" || attribute == "NORMAL" || attribute == "TANGENT")
                        continue;
                    warn(fileName + ": umbra morphs POSITION, NORMAL and TANGENT only; ignoring " +
                         "morph targets of " + quotedText(attribute) + " and others");
                    warnedMorphAttributes = true;
                    break;
                }
                if (warnedMorphAttributes) break;
            }
        }
        if (!warnedColorSets && primitive.attributes.count("POSITION") &&
            primitive.attributes.count("COLOR_1")) {
            warn(fileName + ": umbra uses COLOR_0 only; ignoring COLOR_1 and above");
            warnedColorSets = true;
        }
    }

    // A camera node as the scene meets it.
    struct MetCamera {
        int index;
        glm::dmat4 world;
        std::string node;
    };

    const tinygltf::Model& model;
    const std::string& fileName;
    const Warnings& warn;
    const ImageFileReader& readImageFile;
    const GltfOptions& options;
    AccessorReader reader;
    GltfModel result;
    std::vector<AnimatedNode> animated;  // per node; empty: the static pose
    std::vector<std::optional<glm::dmat4>> locals;  // per node, once made
    std::vector<int> parents;                       // per node, once a skin needs them
    std::vector<MetCamera> metCameras;              // depth first
    std::vector<bool> onPath;
    std::size_t instances = 0;
    bool needsDefaultMaterial = false;
    bool warnedModes = false;
    bool warnedColorSets = false;
    bool warnedMorphAttributes = false;
};

}  // namespace

GltfModel buildGltfModel(const tinygltf::Model& model, const std::string& fileName,
                         const Warnings& warn, const ImageFileReader& readImageFile,
                         const GltfOptions& options) {
    return Loader(model, fileName, warn, readImageFile, options).load();
}

Scene gltfScene(const GltfModel& model, const std::string& fileName) {
    Scene scene;
    addMesh(scene, model.mesh);
    frameModel(scene, fileName);
    if (model.camera) scene.camera = *model.camera;
    if (!model.lights.empty()) scene.lights = model.lights;
    // shading.md §8: a glTF file on its own is tone-mapped (a glTF mesh in a JSON scene is
    // not: that scene's own output rules).
    scene.toneMap = ToneMap::PbrNeutral;
    scene.exposure = 0.0f;
    return scene;
}

}  // namespace umbra
