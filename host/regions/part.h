#pragma once
// A part of a render split into regions (cli.md --region, README "More than one machine"):
// its image file and the sidecar beside it, `<image>.json`, that says which render and
// which rectangle of it the image holds, so that `umbra assemble` can refuse a part from
// another scene, size or setting, a missing or overlapping part, and an image that is not
// the one its sidecar describes.
#include <filesystem>
#include <string>

#include "backend/backend.h"
#include "image/image.h"
#include "pack/pack.h"

namespace umbra {

// What a part's sidecar holds.
struct PartInfo {
    // Every input of the pixels: the packed scene (camera, size, samples, exposure, tone map,
    // depth, geometry, materials, lights), the output and the encoding, hashed. Two parts
    // belong together exactly when theirs are equal.
    std::string render;
    int width = 0;  // the full image
    int height = 0;
    Region region;
    Aov aov = Aov::None;
    Encoding encoding = Encoding::Srgb;
    std::string imageHash;  // of the image file's bytes (hashHex)
    // For people: which scene, backend, device and umbra made it. Not compared.
    std::string scene;
    std::string backend;
    std::string device;
    std::string umbraVersion;
};

// `<image>.json`.
std::filesystem::path sidecarPath(const std::filesystem::path& image);

// PartInfo::render of `scene` rendered as `aov` with `encoding`.
std::string renderFingerprint(const PackedScene& scene, Aov aov, Encoding encoding);

// Writes `image` (the pixels of info.region) to `file` as writeImage does, then its sidecar,
// each atomically; info.imageHash is filled from what was written. If the sidecar cannot be
// written, the image is removed too. Throws InputError like writeImage.
void writePart(const Image& image, const std::filesystem::path& file, PartInfo info);

// The sidecar of the part `image`. Throws InputError of one line, "<sidecar>: ..." for a
// missing, unreadable or malformed one.
PartInfo readPartInfo(const std::filesystem::path& image);

}  // namespace umbra
