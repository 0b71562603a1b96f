#pragma once
// Image files. The extension picks the format (cli.md): .png, .ppm (8-bit), .pfm (float).
#include <filesystem>

#include "image/image.h"

namespace umbra {

// Writes to a temporary file in the same folder and renames it into place, so a failure
// never leaves a partial file. `encoding` applies to 8-bit Color images only; PFM holds the
// floats as they are. Throws InputError for an unknown extension, an empty image, or a file
// that cannot be written (one line: `cannot write FILE: REASON`).
void writeImage(const Image& image, const std::filesystem::path& file, Encoding encoding);

// True for the extensions writeImage understands.
bool isImageExtension(const std::filesystem::path& file);

}  // namespace umbra
