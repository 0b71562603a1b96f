#pragma once
// Texture pictures from PNG and JPEG bytes, decoded by libpng and libjpeg-turbo (Debian keeps
// both patched); the only formats glTF 2.0 allows, and what OBJ models use in practice.
#include <cstdint>
#include <string>
#include <string_view>

#include "scene/scene.h"

namespace umbra {

// umbra's bounds on one texture (README "Meshes"): each side, and the texel count.
inline constexpr int kMaxTextureSide = 16384;
inline constexpr std::uint64_t kMaxTextureTexels = std::uint64_t{1} << 26;  // 256 MiB of RGBA8
// And on all the textures one model file brings (each loader keeps the count).
inline constexpr std::uint64_t kMaxModelTexels = std::uint64_t{1} << 28;  // 1 GiB of RGBA8

// Decodes `bytes` to 8-bit RGBA, chosen by their signature. Throws InputError of one line,
// "<name>: cannot decode the texture: <why>", for anything else or anything malformed.
TextureImage decodeImage(std::string_view bytes, const std::string& name);

}  // namespace umbra
