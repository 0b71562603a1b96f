#pragma once
// A glTF 2.0 model's scene graph, parsed by tinygltf, as umbra's GltfModel.
#include <string>

#include "scene/gltf.h"
#include "scene/gltf_materials.h"
#include "scene/tinygltf.h"

namespace umbra {

// The model's default scene (else its first) as triangles in world space with their
// materials, lights and first camera. Images are decoded when a material first uses one;
// those in files are read through `readImageFile`. Errors as for loadGltf.
GltfModel buildGltfModel(const tinygltf::Model& model, const std::string& fileName,
                         const Warnings& warn, const ImageFileReader& readImageFile);

}  // namespace umbra
