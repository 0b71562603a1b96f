#include "scene/scene.h"

#include <array>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

#include "base/embedded.h"
#include "base/errors.h"
#include "scene/framing.h"
#include "scene/gltf.h"
#include "scene/mesh.h"
#include "scene/obj.h"
#include "scene/scene_files.h"
#include "scene/scene_json.h"

namespace umbra {

int samplesPerAxis(int samples) {
    if (samples < 1 || samples > kMaxSamples) return 0;
    for (int n = 1; n * n <= samples; ++n) {
        if (n * n == samples) return n;
    }
    return 0;
}

std::array<TextureReference*, 6> textureReferences(Material& m) {
    return {&m.diffuseTexture,   &m.emissiveTexture,          &m.normalTexture,
            &m.occlusionTexture, &m.metallicRoughnessTexture, &m.transmissionTexture};
}

std::array<const TextureReference*, 6> textureReferences(const Material& m) {
    return {&m.diffuseTexture,   &m.emissiveTexture,          &m.normalTexture,
            &m.occlusionTexture, &m.metallicRoughnessTexture, &m.transmissionTexture};
}

void printWarning(const std::string& message) {
    std::string line = message;
    for (char& c : line) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    std::cerr << "umbra: warning: " << line << '\n';
}

namespace {

// The flag that set the first of `gltf`'s choices, for a message.
std::string firstGltfFlag(const GltfOptions& gltf) {
    if (gltf.camera) return "--camera " + std::to_string(*gltf.camera);
    if (gltf.scene) return "--scene " + std::to_string(*gltf.scene);
    if (gltf.time) return "--time";
    return "--animation " + std::to_string(gltf.animation.value_or(0));
}

}  // namespace

Scene loadScene(const std::filesystem::path& file, const Warnings& warn,
                const GltfOptions& gltf) {
    // A folder or a missing file is not a format, whatever its name ends with.
    std::error_code error;
    const std::filesystem::file_status status = std::filesystem::status(file, error);
    if (error) failInput(file.string(), "cannot read: " + error.message());
    if (std::filesystem::is_directory(status))
        failInput(file.string(), "cannot read: is a directory");
    const std::string extension = lowercaseExtension(file);
    if (!gltf.empty() && extension != ".gltf" && extension != ".glb") {
        // cli.md: the glTF choices are for a glTF file rendered on its own.
        throw InputError(firstGltfFlag(gltf) + ": only for a .gltf or .glb file rendered on " +
                         "its own, not " + quotedText(file.filename().string()));
    }
    if (extension == ".json") return loadSceneJson(file, warn);
    if (extension == ".obj") {
        // cli.md: a model on its own, with framing.h's camera and lights.
        Scene scene;
        addMesh(scene, loadObj(file, warn));
        frameModel(scene, file.string());
        return scene;
    }
    if (extension == ".gltf" || extension == ".glb") {
        // Its own camera and KHR_lights_punctual lights where it has them (gltf.h).
        return gltfScene(loadGltf(file, warn, gltf), file.string());
    }
    failInput(file.string(), "unknown scene format " + quotedText(extension) +
                                 " (use .json, .gltf, .glb or .obj)");
}

Scene defaultScene() {
    return parseSceneJson(embedded::defaultSceneFiles()[0].text, "default.json (built in)", ".");
}

}  // namespace umbra
