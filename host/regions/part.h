#pragma once
// A part of a render split into regions (cli.md --region, README "More than one machine"):
// its image file and the sidecar beside it, `<image>.json`, that says which render and
// which rectangle of it the image holds, so that `umbra assemble` can refuse a part from
// another scene, size or setting, a missing or overlapping part, and an image that is not
// the one its sidecar describes.
#include <cstdint>
#include <filesystem>
#include <string>

#include "backend/backend.h"
#include "image/image.h"
#include "pack/pack.h"
#include "scene/scene_files.h"

namespace umbra {

// A part's image: its largest, a 16384 x 16384 PFM, is 3 GiB.
inline constexpr ReadLimit kPartFileLimit{std::uintmax_t{4} << 30,
                                          "larger than 4 GiB, more than any part umbra writes"};

// A PNG part holds at most this many pixels: what the PNG decoder reads back
// (scene_files.h's bound on one texture). PPM and PFM parts have no bound but the image's.
inline constexpr std::uint64_t kMaxPngPartPixels = kMaxTextureTexels;

// What a part's sidecar holds.
struct PartInfo {
    // Every input of the pixels, hashed: the packed scene (camera, size, samples, exposure,
    // tone map, depth, geometry, materials, textures, lights), the output, the encoding and
    // the shader variant. Two parts belong together exactly when theirs are equal. The
    // backend is left out on purpose: the parts of one render may come from several devices.
    std::string render;
    int width = 0;  // the full image
    int height = 0;
    Region region;
    Aov aov = Aov::None;
    Encoding encoding = Encoding::Srgb;
    std::string imageHash;  // of the image file's bytes (hashHex)
    // For people: the image's file name, and which scene, backend, device and umbra made
    // it. Not compared (a part and its sidecar may be renamed together).
    std::string scene;
    std::string backend;
    std::string device;
    std::string umbraVersion;
};

// `<image>.json`.
std::filesystem::path sidecarPath(const std::filesystem::path& image);

// PartInfo::render of `scene` rendered as `aov` with `encoding` by the shader `variant` (""
// for the shader built into umbra; else what tells another one apart: its --shader-dir and
// --define flags).
std::string renderFingerprint(const PackedScene& scene, Aov aov, Encoding encoding,
                              const std::string& variant = "");

// Writes `image` (the pixels of info.region) to `file` as writeImage does, then its sidecar,
// each atomically; info.imageHash is filled from what was written. An old sidecar of `file`
// is removed first, and if the new one cannot be written the image is removed too, so that no
// image is left with a sidecar that is not its own. Throws InputError like writeImage.
void writePart(const Image& image, const std::filesystem::path& file, PartInfo info);

// The sidecar of the part `image`. Throws InputError of one line, "<sidecar>: ..." for a
// missing, unreadable or malformed one, or one whose sizes are outside scene-format.md's.
PartInfo readPartInfo(const std::filesystem::path& image);

}  // namespace umbra
