// The scene graph of a glTF 2.0 model (§3.5): nodes and their transforms, meshes and their
// primitives' materials, KHR_lights_punctual lights and the first camera, every index
// checked before it is followed (README "Meshes").
#include "scene/gltf_scene.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "scene/framing.h"
#include "scene/gltf_accessors.h"
#include "scene/gltf_materials.h"
#include "scene/gltf_primitives.h"
#include "scene/scene_files.h"

namespace umbra {
namespace {

// A bound on node instances: a file may reuse a subtree many times.
constexpr std::size_t kMaxNodeInstances = std::size_t{1} << 20;

// ---- The scene graph ----------------------------------------------------------------------

class Loader {
public:
    Loader(const tinygltf::Model& model, const std::string& fileName, const Warnings& warn,
           const ImageFileReader& readImageFile)
        : model(model),
          fileName(fileName),
          warn(warn),
          readImageFile(readImageFile),
          reader(model, fileName) {}

    GltfModel load() {
        readMaterials(model, fileName, warn, readImageFile, result.mesh);
        if (model.scenes.empty()) {
            // No scene: nothing is to be rendered (glTF 2.0 §3.5.1 allows it).
            return std::move(result);
        }
        int sceneIndex = model.defaultScene;
        if (sceneIndex < 0) sceneIndex = 0;
        if (static_cast<std::size_t>(sceneIndex) >= model.scenes.size()) {
            reader.fail("scene " + std::to_string(sceneIndex) + " is not in the file (it has " +
                        std::to_string(model.scenes.size()) + ")");
        }
        onPath.assign(model.nodes.size(), false);
        for (int root : model.scenes[static_cast<std::size_t>(sceneIndex)].nodes) {
            visit(root, glm::dmat4(1.0), "scene " + std::to_string(sceneIndex));
        }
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
    glm::dmat4 localMatrix(const tinygltf::Node& node, const std::string& name) const {
        const auto finite = [](const std::vector<double>& v) {
            return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
        };
        if (!finite(node.matrix) || !finite(node.translation) || !finite(node.rotation) ||
            !finite(node.scale)) {
            reader.fail(name + " has a transform that is not finite");
        }
        if (!node.matrix.empty()) {
            if (node.matrix.size() != 16) reader.fail(name + ": matrix must have 16 numbers");
            glm::dmat4 m(1.0);
            for (int c = 0; c < 4; ++c) {
                for (int r = 0; r < 4; ++r)
                    m[c][r] = node.matrix[static_cast<std::size_t>(c * 4 + r)];
            }
            return m;
        }
        glm::dmat4 t(1.0);
        if (!node.translation.empty()) {
            if (node.translation.size() != 3)
                reader.fail(name + ": translation must have 3 numbers");
            t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
        }
        glm::dmat4 r(1.0);
        if (!node.rotation.empty()) {
            if (node.rotation.size() != 4) reader.fail(name + ": rotation must have 4 numbers");
            glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
            const double length = glm::length(q);
            if (length > 0.0) q = q / length;
            r = glm::mat4_cast(q);
        }
        glm::dmat4 s(1.0);
        if (!node.scale.empty()) {
            if (node.scale.size() != 3) reader.fail(name + ": scale must have 3 numbers");
            s[0][0] = node.scale[0];
            s[1][1] = node.scale[1];
            s[2][2] = node.scale[2];
        }
        return t * r * s;
    }

    void visit(int index, const glm::dmat4& parent, const std::string& from) {
        if (index < 0 || static_cast<std::size_t>(index) >= model.nodes.size()) {
            reader.fail(from + " names node " + std::to_string(index) + ", but the file has " +
                        std::to_string(model.nodes.size()));
        }
        const auto i = static_cast<std::size_t>(index);
        const std::string name = "node " + std::to_string(index);
        if (onPath[i]) reader.fail(name + " is its own ancestor (a cycle in the node hierarchy)");
        if (++instances > kMaxNodeInstances) {
            reader.fail("the node hierarchy has more than 2^20 node instances");
        }
        const tinygltf::Node& node = model.nodes[i];
        const glm::dmat4 world = parent * localMatrix(node, name);
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 4; ++r) {
                if (!std::isfinite(world[c][r]))
                    reader.fail(name + ": its world transform is not finite");
            }
        }
        if (node.mesh >= 0) addMesh(node.mesh, world, name);
        if (node.mesh < -1 ||
            (node.mesh >= 0 && static_cast<std::size_t>(node.mesh) >= model.meshes.size()))
            reader.fail(name + " names mesh " + std::to_string(node.mesh) + ", not in the file");
        if (node.camera >= 0 && !result.camera) result.camera = camera(node.camera, world, name);
        const auto light = node.extensions.find("KHR_lights_punctual");
        if (light != node.extensions.end() && light->second.Has("light")) {
            const tinygltf::Value& value = light->second.Get("light");
            if (!value.IsNumber())
                reader.fail(name + ": KHR_lights_punctual light must be a number");
            addLight(value.GetNumberAsInt(), world, name);
        }
        onPath[i] = true;
        for (int child : node.children) visit(child, world, name);
        onPath[i] = false;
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
        result.lights.push_back(light);
    }

    void addMesh(int index, const glm::dmat4& world, const std::string& name) {
        if (static_cast<std::size_t>(index) >= model.meshes.size()) {
            reader.fail(name + " names mesh " + std::to_string(index) + ", but the file has " +
                        std::to_string(model.meshes.size()));
        }
        const std::string meshName = "mesh " + std::to_string(index);
        Mesh part;
        const auto& primitives = model.meshes[static_cast<std::size_t>(index)].primitives;
        for (std::size_t p = 0; p < primitives.size(); ++p) {
            addPrimitive(primitives[p], part, meshName + " primitive " + std::to_string(p));
        }
        if (glm::determinant(glm::dmat3(world)) == 0.0) return;  // scaled to nothing: unseen
        if (!transformMesh(part, world)) {
            reader.fail(name + " moves a vertex of " + meshName + " out of float range");
        }
        if (result.mesh.triangles.size() + part.triangles.size() > kMaxModelTriangles) {
            reader.fail("the model has more than 2^26 triangles");
        }
        result.mesh.triangles.insert(result.mesh.triangles.end(), part.triangles.begin(),
                                     part.triangles.end());
    }

    void addPrimitive(const tinygltf::Primitive& primitive, Mesh& part, const std::string& name) {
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
        appendTriangles(model, reader, primitive, mode, material, name, part.triangles);
        if (!warnedColorSets && primitive.attributes.count("POSITION") &&
            primitive.attributes.count("COLOR_1")) {
            warn(fileName + ": umbra uses COLOR_0 only; ignoring COLOR_1 and above");
            warnedColorSets = true;
        }
    }

    const tinygltf::Model& model;
    const std::string& fileName;
    const Warnings& warn;
    const ImageFileReader& readImageFile;
    AccessorReader reader;
    GltfModel result;
    std::vector<bool> onPath;
    std::size_t instances = 0;
    bool needsDefaultMaterial = false;
    bool warnedModes = false;
    bool warnedColorSets = false;
};

}  // namespace

GltfModel buildGltfModel(const tinygltf::Model& model, const std::string& fileName,
                         const Warnings& warn, const ImageFileReader& readImageFile) {
    return Loader(model, fileName, warn, readImageFile).load();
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
