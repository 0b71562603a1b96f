#pragma once
// Wavefront OBJ models and their MTL materials, read strictly by hand (README "Meshes").
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "scene/mesh.h"
#include "scene/scene.h"
#include "scene/scene_files.h"

namespace umbra {

// Reads an .obj file and the .mtl files it names (relative to its folder). The mesh's
// materials are those its faces use, in the order of first use; faces without a usable
// material get scene-format.md's default material, named "default". Every error is an
// InputError of one line, "<file>:<line>: <what>", or "<file>: cannot read: <reason>".
// map_Kd and map_Ke textures are decoded (PNG, JPEG); a texture file that cannot be read
// is a warning and leaves the colour alone, one that cannot be decoded is an error.
// Warnings (ignored statements and texture maps, a missing .mtl or texture file, an unknown
// material) go to `warn`, at most one per kind and file.
Mesh loadObj(const std::filesystem::path& file, const Warnings& warn = printWarning);

// The same from text already read: `fileName` names it in messages, `baseDir` resolves
// mtllib. For tests and fuzzing: any text is either loaded or refused with an InputError.
Mesh parseObj(std::string_view text, const std::string& fileName,
              const std::filesystem::path& baseDir, const Warnings& warn = printWarning);

// A material of an .mtl file with the texture files it names (relative to the .mtl file's
// folder; empty: none). Material::diffuseTexture and emissiveTexture stay -1 until the OBJ
// reader loads these.
struct MtlMaterial {
    Material material;
    std::string diffuseMap;           // map_Kd
    std::string emissiveMap;          // map_Ke
    Wrap diffuseWrap = Wrap::Repeat;  // -clamp on: Clamp
    Wrap emissiveWrap = Wrap::Repeat;
};

// One .mtl file's materials, in file order; names are unique (a repeated newmtl is a
// warning and the first definition stays). Errors as for parseObj.
std::vector<MtlMaterial> parseMtl(std::string_view text, const std::string& fileName,
                                  const Warnings& warn = printWarning);

}  // namespace umbra
