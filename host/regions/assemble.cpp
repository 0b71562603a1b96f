#include "regions/assemble.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "base/errors.h"
#include "base/interruption.h"
#include "cache/disk_cache.h"
#include "image/write.h"
#include "regions/part.h"
#include "scene/image_decode.h"
#include "scene/scene_files.h"

namespace umbra {

namespace fs = std::filesystem;

namespace {

struct Part {
    fs::path file;
    PartInfo info;
    std::string bytes;  // the image file
};

std::string sizeText(int width, int height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

// A PPM or PFM header as writeImage writes it: four fields (magic, width, height, and the
// maximum value or the scale), each ended by one whitespace byte; `offset` is where the
// pixels start.
struct Header {
    std::string magic;
    long long width = 0;
    long long height = 0;
    std::string last;
    std::size_t offset = 0;
};

Header readHeader(const Part& part) {
    const std::string& bytes = part.bytes;
    std::size_t at = 0;
    auto field = [&] {
        std::string text;
        while (at < bytes.size() && bytes[at] != ' ' && bytes[at] != '\n' && text.size() < 32)
            text += bytes[at++];
        if (at >= bytes.size() || text.empty())
            failInput(part.file.string(), "not an image umbra wrote (its header is cut short)");
        ++at;  // the whitespace byte
        return text;
    };
    auto number = [&] {
        const std::string text = field();
        long long value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error != std::errc() || end != text.data() + text.size())
            failInput(part.file.string(), "not an image umbra wrote (no size in its header)");
        return value;
    };
    Header header;
    header.magic = field();
    header.width = number();
    header.height = number();
    header.last = field();
    header.offset = at;
    return header;
}

// The part's pixels checked against its region: the image's size must be the region's.
void checkSize(const Part& part, long long width, long long height) {
    const Region& r = part.info.region;
    if (width != r.width || height != r.height) {
        failInput(part.file.string(), "the image is " + std::to_string(width) + "x" +
                                          std::to_string(height) + ", its region " + regionText(r) +
                                          " is " + sizeText(r.width, r.height));
    }
}

// A PFM that writeImage wrote: little-endian (scale -1), rows from the bottom up.
void copyPfm(const Part& part, Image& full) {
    const Header header = readHeader(part);
    if (header.magic != "PF" || header.last != "-1.0")
        failInput(part.file.string(), "not a PFM that umbra wrote");
    checkSize(part, header.width, header.height);
    const Region& r = part.info.region;
    const std::size_t rowBytes = static_cast<std::size_t>(r.width) * 12;
    if (part.bytes.size() - header.offset != rowBytes * static_cast<std::size_t>(r.height))
        failInput(part.file.string(), "the PFM's pixels are cut short");
    const auto* bytes = reinterpret_cast<const unsigned char*>(part.bytes.data()) + header.offset;
    for (int y = 0; y < r.height; ++y) {
        const unsigned char* row = bytes + rowBytes * static_cast<std::size_t>(r.height - 1 - y);
        for (int x = 0; x < r.width; ++x) {
            glm::vec3& pixel = full.at(r.x + x, r.y + y);
            for (int c = 0; c < 3; ++c) {
                const unsigned char* b = row + 12 * static_cast<std::size_t>(x) + 4 * c;
                const std::uint32_t bits = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 |
                                           std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
                std::memcpy(&pixel[c], &bits, sizeof bits);
            }
        }
    }
}

// The RGB bytes of an 8-bit part, rows from the top.
std::vector<std::uint8_t> eightBitPixels(const Part& part) {
    const Region& r = part.info.region;
    std::vector<std::uint8_t> rgb;
    if (lowercaseExtension(part.file) == ".ppm") {
        const Header header = readHeader(part);
        if (header.magic != "P6" || header.last != "255")
            failInput(part.file.string(), "not a PPM that umbra wrote");
        checkSize(part, header.width, header.height);
        const std::size_t size = static_cast<std::size_t>(r.width) * r.height * 3;
        if (part.bytes.size() - header.offset != size)
            failInput(part.file.string(), "the PPM's pixels are cut short");
        rgb.assign(part.bytes.begin() + static_cast<std::ptrdiff_t>(header.offset),
                   part.bytes.end());
        return rgb;
    }
    const TextureImage png = decodeImage(part.bytes, part.file.string());
    checkSize(part, png.width, png.height);
    rgb.reserve(static_cast<std::size_t>(png.width) * png.height * 3);
    for (std::size_t i = 0; i < png.rgba.size(); i += 4)
        rgb.insert(rgb.end(), png.rgba.begin() + static_cast<std::ptrdiff_t>(i),
                   png.rgba.begin() + static_cast<std::ptrdiff_t>(i + 3));
    return rgb;
}

// Every pixel of the full image in exactly one part's region: a coverage bit per pixel.
void checkTiling(const std::vector<Part>& parts, int width, int height) {
    std::vector<bool> covered(static_cast<std::size_t>(width) * height, false);
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const Region& r = parts[i].info.region;
        for (int y = r.y; y < r.y + r.height; ++y) {
            for (int x = r.x; x < r.x + r.width; ++x) {
                const std::size_t index = static_cast<std::size_t>(y) * width + x;
                if (!covered[index]) {
                    covered[index] = true;
                    continue;
                }
                for (std::size_t j = 0; j < i; ++j) {
                    const Region& o = parts[j].info.region;
                    if (x >= o.x && x < o.x + o.width && y >= o.y && y < o.y + o.height) {
                        throw InputError(parts[i].file.string() + ": its region " + regionText(r) +
                                         " overlaps " + parts[j].file.string() + "'s " +
                                         regionText(o) + " at pixel " + std::to_string(x) + "," +
                                         std::to_string(y));
                    }
                }
            }
        }
    }
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            if (!covered[static_cast<std::size_t>(y) * width + x]) {
                throw InputError("the parts leave pixel " + std::to_string(x) + "," +
                                 std::to_string(y) + " of the " + sizeText(width, height) +
                                 " image uncovered (a part is missing)");
            }
        }
    }
}

// The parts must be of the first part's render, in its format.
void checkSameRender(const std::vector<Part>& parts) {
    const Part& first = parts.front();
    for (const Part& part : parts) {
        const std::string name = part.file.string();
        if (part.info.width != first.info.width || part.info.height != first.info.height) {
            throw InputError(name + ": a part of a " + sizeText(part.info.width, part.info.height) +
                             " image, " + first.file.string() + " of a " +
                             sizeText(first.info.width, first.info.height) + " image");
        }
        if (part.info.render != first.info.render) {
            throw InputError(name + ": a part of another render than " + first.file.string() +
                             " (the scene, its settings, the output or the encoding differ)");
        }
        if (lowercaseExtension(part.file) != lowercaseExtension(first.file)) {
            throw InputError(name + ": a " + lowercaseExtension(part.file) + " part, " +
                             first.file.string() + " is " + lowercaseExtension(first.file));
        }
    }
}

}  // namespace

Assembly assembleParts(const std::vector<fs::path>& files, const fs::path& output) {
    if (files.empty()) throw InputError("assemble: no parts given");
    if (!isImageExtension(output)) {
        throw InputError(output.string() + ": unknown image format \"" +
                         output.extension().string() + "\" (use .png, .ppm or .pfm)");
    }
    std::vector<Part> parts;
    std::vector<fs::path> seen;
    for (const fs::path& file : files) {
        std::error_code error;
        fs::path canonical = fs::weakly_canonical(file, error);
        if (error) canonical = fs::absolute(file, error).lexically_normal();
        if (std::find(seen.begin(), seen.end(), canonical) != seen.end())
            throw InputError(file.string() + ": given twice");
        seen.push_back(canonical);
        Part part{file, readPartInfo(file), {}};
        if (!isImageExtension(file)) {
            throw InputError(file.string() + ": unknown image format \"" +
                             file.extension().string() + "\" (parts are .png, .ppm or .pfm)");
        }
        part.bytes = readFileBounded(file, file.string(), kPartFileLimit);
        if (hashHex(part.bytes) != part.info.imageHash) {
            failInput(file.string(), "not the image its sidecar " + sidecarPath(file).string() +
                                         " describes (written again since?)");
        }
        parts.push_back(std::move(part));
        throwIfInterrupted();
    }
    checkSameRender(parts);
    const PartInfo& info = parts.front().info;
    checkTiling(parts, info.width, info.height);

    Assembly assembly{info.width, info.height, imageKindOf(info.aov)};
    if (!isEightBitExtension(parts.front().file)) {
        Image full(info.width, info.height, assembly.kind);
        for (Part& part : parts) {
            copyPfm(part, full);
            part.bytes = {};  // each file's bytes held no longer than needed
        }
        throwIfInterrupted();
        writeImage(full, output, info.encoding);
        return assembly;
    }
    if (!isEightBitExtension(output)) {
        throw InputError(output.string() +
                         ": 8-bit parts make a .png or .ppm, not a PFM "
                         "(render the parts as .pfm for a PFM)");
    }
    const std::size_t rowBytes = static_cast<std::size_t>(info.width) * 3;
    std::vector<std::uint8_t> full(rowBytes * info.height);
    for (Part& part : parts) {
        const std::vector<std::uint8_t> rgb = eightBitPixels(part);
        part.bytes = {};
        const Region& r = part.info.region;
        for (int y = 0; y < r.height; ++y) {
            std::memcpy(full.data() + rowBytes * (r.y + y) + 3 * static_cast<std::size_t>(r.x),
                        rgb.data() + static_cast<std::size_t>(y) * r.width * 3,
                        static_cast<std::size_t>(r.width) * 3);
        }
        throwIfInterrupted();
    }
    writeEightBitImage(full, info.width, info.height, output);
    return assembly;
}

}  // namespace umbra
