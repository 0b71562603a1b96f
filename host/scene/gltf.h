#pragma once
// glTF 2.0 models (.gltf with external or data-URI buffers, .glb), read with tinygltf and
// checked by hand before any byte is used (README "Meshes").
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scene/mesh.h"
#include "scene/scene.h"

namespace umbra {

// What a glTF file brings: its geometry and materials as a Mesh (world transforms of its
// node hierarchy, skins and morph targets already applied), and for rendering it on its own,
// its KHR_lights_punctual lights and the chosen camera of its scene (the first by default).
struct GltfModel {
    Mesh mesh;
    std::vector<Light> lights;
    std::optional<Camera> camera;
};

// Reads a .gltf or .glb file (by extension). Buffers are read only from regular files inside
// the model's folder. Every error is an InputError of one line, "<file>: <what>". Warnings
// (textures ignored, primitive modes skipped) go to `warn`, at most one per kind and file.
// `options` choose the scene, the camera and the moment of an animation (scene.h); a choice
// the file does not have is an InputError naming how many it has.
GltfModel loadGltf(const std::filesystem::path& file, const Warnings& warn = printWarning,
                   const GltfOptions& options = {});

// A glTF file rendered on its own (cli.md): its camera, else framing.h's; its lights, else
// framing.h's rig; framing.h's ambient, background, samples and encoding; shading.md §8's
// pbrNeutral tone map at exposure 0 (the command line's flags apply after).
Scene gltfScene(const GltfModel& model, const std::string& fileName);

// Whether umbra implements the glTF extension `name`: a file may require it, and using it
// gives no warning.
bool implementsGltfExtension(const std::string& name);

}  // namespace umbra
