#pragma once
// Texture pictures from PNG and JPEG bytes, decoded by libpng and libjpeg-turbo (Debian keeps
// both patched); the only formats glTF 2.0 allows, and what OBJ models use in practice.
#include <string>
#include <string_view>

#include "scene/scene.h"
#include "scene/scene_files.h"

namespace umbra {

// Decodes `bytes` to 8-bit RGBA, chosen by their signature, within scene_files.h's bounds on
// one texture: the stored samples as they are (a PNG's gAMA, sRGB and iCCP chunks are ignored,
// as glTF 2.0 asks), 16-bit PNG channels rounded to 8 bits, (c * 255 + 32767) / 65535, so that
// shading.md §3a decodes them like any 8-bit texel. Throws InputError of one line,
// "<name>: cannot decode the texture: <why>", for anything else or anything malformed.
TextureImage decodeImage(std::string_view bytes, const std::string& name);

}  // namespace umbra
