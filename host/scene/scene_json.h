#pragma once
// The JSON scene format of scene-format.md.
#include <filesystem>
#include <string>
#include <string_view>

#include "scene/scene.h"

namespace umbra {

// Parses `text` as a scene. `fileName` names the source in errors; `baseDir` resolves
// relative paths. Every error is an InputError whose message is one line:
// "<fileName>: <JSON path>: <what is wrong>", e.g. "a.json: objects[3].radius: must be > 0".
Scene parseSceneJson(std::string_view text, const std::string& fileName,
                     const std::filesystem::path& baseDir);

// Reads and parses a .json scene file.
Scene loadSceneJson(const std::filesystem::path& file);

}  // namespace umbra
