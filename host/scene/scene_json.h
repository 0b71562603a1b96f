#pragma once
// The JSON scene format of scene-format.md.
#include <filesystem>
#include <string>
#include <string_view>

#include "scene/scene.h"

namespace umbra {

// Parses `text` as a scene. `fileName` names the source in errors; `baseDir` resolves
// relative paths (mesh files). Every error is an InputError whose message is one line:
// "<fileName>: <JSON path>: <what is wrong>", e.g. "a.json: objects[3].radius: must be > 0".
// Warnings from the mesh files go to `warn`.
Scene parseSceneJson(std::string_view text, const std::string& fileName,
                     const std::filesystem::path& baseDir, const Warnings& warn = printWarning);

// Reads and parses a .json scene file.
Scene loadSceneJson(const std::filesystem::path& file, const Warnings& warn = printWarning);

}  // namespace umbra
