#pragma once
// glTF 2.0 materials (§3.9) and the textures and images they use, as umbra's.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "scene/mesh.h"
#include "scene/scene.h"
#include "scene/tinygltf.h"

namespace umbra {

// The bytes of an image file that the model names by `uri`, or an InputError.
using ImageFileReader = std::function<std::string(const std::string& uri)>;

// Appends the model's materials to mesh.materials in file order, and the textures and
// images they use to mesh.textures and mesh.images (each decoded once; those in files read
// through `readImageFile`). Warnings, at most one per kind, go to `warn`.
void readMaterials(const tinygltf::Model& model, const std::string& fileName, const Warnings& warn,
                   const ImageFileReader& readImageFile, Mesh& mesh);

// What a primitive without a material gets: glTF's default material (§3.9.6).
Material defaultGltfMaterial();

// values[i] when it is a finite number, else `fallback` (glTF's optional factors).
double numberOr(const std::vector<double>& values, std::size_t i, double fallback);

}  // namespace umbra
