#pragma once
// `umbra assemble` (README "More than one machine"): parts of one render, each the image of
// a region with its sidecar (regions/part.h), put together into the full image.
#include <filesystem>
#include <vector>

#include "image/image.h"

namespace umbra {

// What was assembled.
struct Assembly {
    int width = 0;  // the full image
    int height = 0;
    ImageKind kind = ImageKind::Color;
};

// Checks that `parts` are of one render (the same scene, size, settings, output and
// encoding, and one image format), that each image is the one its sidecar describes, and
// that their regions tile the full image exactly (no gap, no overlap); then writes the full
// image to `output` atomically, as writeImage does. PFM parts make any format: their floats
// are the full render's, so an 8-bit output is encoded from them exactly as a full render
// encodes it (an 8-bit depth output is scaled by the whole image's largest t). 8-bit parts make
// a .png or .ppm. Throws InputError of one line naming the part at fault.
Assembly assembleParts(const std::vector<std::filesystem::path>& parts,
                       const std::filesystem::path& output);

}  // namespace umbra
