#pragma once
// Image files. The extension picks the format (cli.md): .png, .ppm (8-bit), .pfm (float).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "image/image.h"

namespace umbra {

// Writes to a temporary file in the same folder and renames it into place, so a failure
// never leaves a partial file. `encoding` applies to 8-bit Color images only; PFM holds the
// floats as they are. Throws InputError for an unknown extension, an empty image, or a file
// that cannot be written (one line: `cannot write FILE: REASON`).
void writeImage(const Image& image, const std::filesystem::path& file, Encoding encoding);

// 8-bit RGB bytes (width * height * 3, rows from the top, as toEightBit gives them) as a .png
// or .ppm file, the same way: an assembled image of 8-bit parts (umbra assemble).
void writeEightBitImage(const std::vector<std::uint8_t>& rgb, int width, int height,
                        const std::filesystem::path& file);

// `text` as the whole file, the same way (a region's sidecar).
void writeTextFile(const std::string& text, const std::filesystem::path& file);

// True for the extensions writeImage understands.
bool isImageExtension(const std::filesystem::path& file);

// True for .png and .ppm.
bool isEightBitExtension(const std::filesystem::path& file);

}  // namespace umbra
