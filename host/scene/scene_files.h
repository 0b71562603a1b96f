#pragma once
// What the scene loaders share about files (README "Meshes"): the bounds on what a scene or
// a model may bring, one bounded reader with one policy for every file they read, and the
// way names and text from a file are shown in a message.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace umbra {

// A JSON scene: far beyond any hand-written one; a bound on what one bad path can cost.
inline constexpr std::uintmax_t kMaxSceneBytes = std::uintmax_t{256} << 20;  // 256 MiB
// An OBJ, MTL or texture file each; a glTF file with all its buffers and images together.
inline constexpr std::uintmax_t kMaxModelBytes = std::uintmax_t{1} << 30;  // 1 GiB
// The triangles of one model: what a small file of many-cornered faces can ask for (about
// 6 GB of Scene).
inline constexpr std::size_t kMaxModelTriangles = std::size_t{1} << 26;
// One texture: each side, and the texel count.
inline constexpr int kMaxTextureSide = 16384;
inline constexpr std::uint64_t kMaxTextureTexels = std::uint64_t{1} << 26;  // 256 MiB of RGBA8
// All the textures of one model file (each loader keeps the count).
inline constexpr std::uint64_t kMaxModelTexels = std::uint64_t{1} << 28;  // 1 GiB of RGBA8

// How many bytes a read may bring, and what a refusal says ("larger than ...").
struct ReadLimit {
    std::uintmax_t maxBytes;
    std::string_view tooLarge;
};
inline constexpr ReadLimit kSceneFileLimit{kMaxSceneBytes,
                                           "larger than 256 MiB, the limit for a scene"};
inline constexpr ReadLimit kModelFileLimit{kMaxModelBytes,
                                           "larger than 1 GiB, the limit for a model file"};

// The bytes of `file`, which must be a regular file (a folder, FIFO or device is refused
// before anything is read) within `limit`, both by its size and by what the read brings (a
// file that grows is stopped too). Throws an InputError of one line, "<name>: cannot read:
// <reason>": "is a directory", "is not a regular file", the limit's text, or errno's text.
std::string readFileBounded(const std::filesystem::path& file, const std::string& name,
                            const ReadLimit& limit);

// The file's extension in lower case ("model.GLB": ".glb"), which picks its format.
std::string lowercaseExtension(const std::filesystem::path& file);

// Throws an InputError of one line, "<fileName>: <what>", control characters made '?'.
[[noreturn]] void failInput(const std::string& fileName, std::string_view what);

// A name or text from a file, for a message: in double quotes, ASCII and one line (quotes,
// backslashes and line breaks escaped as in C, other bytes outside printable ASCII as \xNN),
// cut with "..." after about 60 characters.
std::string quotedText(std::string_view text);

}  // namespace umbra
