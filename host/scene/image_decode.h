#pragma once
// Texture pictures from PNG and JPEG bytes, decoded by libpng and libjpeg-turbo (Debian keeps
// both patched); the only formats glTF 2.0 allows, and what OBJ models use in practice.
#include <string>
#include <string_view>

#include "scene/scene.h"
#include "scene/scene_files.h"

namespace umbra {

// Decodes `bytes` to 8-bit RGBA, chosen by their signature, within scene_files.h's bounds on
// one texture. Throws InputError of one line,
// "<name>: cannot decode the texture: <why>", for anything else or anything malformed.
TextureImage decodeImage(std::string_view bytes, const std::string& name);

}  // namespace umbra
