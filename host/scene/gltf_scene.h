#pragma once
// A glTF 2.0 model's scene graph, parsed by tinygltf, as umbra's GltfModel.
#include <string>

#include "scene/gltf.h"
#include "scene/gltf_materials.h"
#include "scene/tinygltf.h"

namespace umbra {

// The model's chosen scene (by default its default scene, else its first) as triangles in
// world space, posed (an animation sampled, then morph targets and skins applied), with their
// materials, lights and chosen camera. Images are decoded when a material first uses one;
// those in files are read through `readImageFile`. Errors as for loadGltf.
GltfModel buildGltfModel(const tinygltf::Model& model, const std::string& fileName,
                         const Warnings& warn, const ImageFileReader& readImageFile,
                         const GltfOptions& options = {});

}  // namespace umbra
