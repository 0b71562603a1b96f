#pragma once
// Wavefront OBJ models and their MTL materials, read strictly by hand (README "Meshes").
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "scene/mesh.h"
#include "scene/scene.h"

namespace umbra {

// Files above this are refused before they are read.
inline constexpr std::uintmax_t kMaxModelBytes = std::uintmax_t{1} << 30;  // 1 GiB
// A bound on what a small file of many-cornered faces can ask for (about 6 GB of Scene).
inline constexpr std::size_t kMaxObjTriangles = std::size_t{1} << 26;

// Reads an .obj file and the .mtl files it names (relative to its folder). The mesh's
// materials are those its faces use, in the order of first use; faces without a usable
// material get scene-format.md's default material, named "default". Every error is an
// InputError of one line, "<file>:<line>: <what>", or "<file>: cannot read: <reason>".
// Warnings (ignored statements and textures, a missing .mtl file, an unknown material) go
// to `warn`, at most one per kind and file.
Mesh loadObj(const std::filesystem::path& file, const Warnings& warn = printWarning);

// The same from text already read: `fileName` names it in messages, `baseDir` resolves
// mtllib. For tests and fuzzing: any text is either loaded or refused with an InputError.
Mesh parseObj(std::string_view text, const std::string& fileName,
              const std::filesystem::path& baseDir, const Warnings& warn = printWarning);

// One .mtl file's materials, in file order; names are unique (a repeated newmtl is a
// warning and the first definition stays). Errors as for parseObj.
std::vector<Material> parseMtl(std::string_view text, const std::string& fileName,
                               const Warnings& warn = printWarning);

}  // namespace umbra
