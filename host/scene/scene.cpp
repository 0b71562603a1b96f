#include "scene/scene.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "embedded.h"
#include "errors.h"
#include "scene/scene_json.h"

namespace umbra {

int samplesPerAxis(int samples) {
    if (samples < 1 || samples > kMaxSamples) return 0;
    for (int n = 1; n * n <= samples; ++n) {
        if (n * n == samples) return n;
    }
    return 0;
}

Scene loadScene(const std::filesystem::path& file) {
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension == ".json") return loadSceneJson(file);
    if (extension == ".gltf" || extension == ".glb" || extension == ".obj") {
        throw InputError(file.string() + ": " + extension +
                         " files are not supported yet (meshes come in a later version)");
    }
    throw InputError(file.string() + ": unknown scene format \"" + extension +
                     "\" (use .json, .gltf, .glb or .obj)");
}

Scene defaultScene() {
    return parseSceneJson(embedded::defaultSceneFiles()[0].text, "default.json (built in)", ".");
}

}  // namespace umbra
