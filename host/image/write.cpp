#include "image/write.h"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "base/errors.h"
#include "base/interruption.h"
#include "base/test_faults.h"

// Static, so that another library in the program (a glTF loader, say) may carry its own copy.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wconversion"
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

namespace umbra {

namespace fs = std::filesystem;

namespace {

enum class Format { Png, Ppm, Pfm };

std::optional<Format> formatOf(const fs::path& file) {
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension == ".png") return Format::Png;
    if (extension == ".ppm") return Format::Ppm;
    if (extension == ".pfm") return Format::Pfm;
    return std::nullopt;
}

[[noreturn]] void failWrite(const fs::path& file, const std::string& reason) {
    throw InputError("cannot write " + file.string() + ": " + reason);
}

// The C library's reason (strerror's text), or a plain one where the call set no errno.
std::string errnoReason(int error) {
    return error != 0 ? std::generic_category().message(error) : "write failed";
}

// DESIGN.md "Errors": the image goes to a temporary file in the target's folder (so the
// rename stays on one file system and is atomic) and is renamed into place by commit().
// Until then the destructor removes it, so a failure leaves neither a partial image nor
// the temporary behind. An interruption (base/interruption.h) before the rename is such a
// failure: the target keeps whatever it held.
class TemporaryFile {
public:
    explicit TemporaryFile(const fs::path& target) : target_(target), path_(temporaryPath(target)) {
        errno = 0;
        stream_ = std::fopen(path_.c_str(), "wb");
        if (stream_ == nullptr) failWrite(target_, errnoReason(errno));
        interruption::temporaryFile.store(path_.c_str());
    }
    TemporaryFile(const TemporaryFile&) = delete;
    TemporaryFile& operator=(const TemporaryFile&) = delete;

    ~TemporaryFile() {
        interruption::temporaryFile.store(nullptr);
        if (stream_ != nullptr) std::fclose(stream_);
        if (!committed_) {
            std::error_code ignored;
            fs::remove(path_, ignored);
        }
    }

    void write(const void* data, std::size_t size) {
        if (size == 0) return;
        errno = 0;
        if (std::fwrite(data, 1, size, stream_) != size) failWrite(target_, errnoReason(errno));
        if (faultInjected(Fault::SignalWhileWriting)) std::raise(SIGTERM);
    }

    void write(const std::string& text) { write(text.data(), text.size()); }

    // fclose reports what buffering delayed (a full disk shows up here, not in fwrite).
    void commit() {
        std::FILE* stream = stream_;
        stream_ = nullptr;
        errno = 0;
        if (std::fclose(stream) != 0) failWrite(target_, errnoReason(errno));
        // The last moment to stop: after the rename the image is done, and a signal that
        // arrives then finds no work left to stop.
        throwIfInterrupted();
        std::error_code error;
        fs::rename(path_, target_, error);
        if (error) failWrite(target_, error.message());
        committed_ = true;
    }

private:
    // `.<name>.tmp-<pid>-<counter>`: hidden, and unique across processes and threads.
    static fs::path temporaryPath(const fs::path& target) {
        static std::atomic<unsigned> counter{0};
        const std::string name = "." + target.filename().string() + ".tmp-" +
                                 std::to_string(::getpid()) + "-" + std::to_string(counter++);
        return target.parent_path() / name;
    }

    fs::path target_;
    fs::path path_;
    std::FILE* stream_ = nullptr;
    bool committed_ = false;
};

// stb hands over the whole PNG in one or more pieces; the callback must not throw through
// stb's C code (it would leak stb's buffer), so it collects and the caller writes.
void collectBytes(void* context, void* data, int size) {
    auto* bytes = static_cast<std::vector<std::uint8_t>*>(context);
    const auto* begin = static_cast<const std::uint8_t*>(data);
    bytes->insert(bytes->end(), begin, begin + size);
}

void writePng(TemporaryFile& out, const std::vector<std::uint8_t>& rgb, int width, int height,
              const fs::path& file) {
    std::vector<std::uint8_t> png;
    if (stbi_write_png_to_func(collectBytes, &png, width, height, 3, rgb.data(), width * 3) == 0)
        failWrite(file, "PNG encoding failed");
    out.write(png.data(), png.size());
}

// Binary PPM (P6), maxval 255.
void writePpm(TemporaryFile& out, const std::vector<std::uint8_t>& rgb, int width, int height) {
    out.write("P6\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n");
    out.write(rgb.data(), rgb.size());
}

// PFM colour: a negative scale means little-endian, and rows run from the bottom up. The
// floats are written as they are, never clamped (shading.md §5: the averaged tone-mapped
// values, above 1 only with tone map `none`; for AOVs t, or the primitive index with -1 for
// no hit). Bytes are laid out by hand, so the file is little-endian whatever the host.
void writePfm(TemporaryFile& out, const Image& image) {
    out.write("PF\n" + std::to_string(image.width) + " " + std::to_string(image.height) +
              "\n-1.0\n");
    std::vector<std::uint8_t> row(static_cast<std::size_t>(image.width) * 12);
    for (int y = image.height - 1; y >= 0; --y) {
        std::size_t i = 0;
        for (int x = 0; x < image.width; ++x) {
            const glm::vec3& p = image.at(x, y);
            for (float value : {p.x, p.y, p.z}) {
                std::uint32_t bits = 0;
                std::memcpy(&bits, &value, sizeof bits);
                for (int shift = 0; shift < 32; shift += 8)
                    row[i++] = static_cast<std::uint8_t>(bits >> shift);
            }
        }
        out.write(row.data(), row.size());
    }
}

}  // namespace

bool isImageExtension(const fs::path& file) {
    return formatOf(file).has_value();
}

bool isEightBitExtension(const fs::path& file) {
    const std::optional<Format> format = formatOf(file);
    return format && *format != Format::Pfm;
}

void writeImage(const Image& image, const fs::path& file, Encoding encoding) {
    const std::optional<Format> format = formatOf(file);
    if (!format)
        throw InputError(file.string() + ": unknown image format \"" + file.extension().string() +
                         "\" (use .png, .ppm or .pfm)");
    if (image.width <= 0 || image.height <= 0 || image.pixels.empty())
        failWrite(file, "the image is empty");
    if (image.pixels.size() !=
        static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
        throw std::logic_error("writeImage: pixel count does not match width * height");

    // shading.md §5: 8-bit images clamp to [0, 1] before encoding (toEightBit), and the
    // encoding is for colour only; PFM holds the floats as they are.
    if (*format != Format::Pfm) {
        writeEightBitImage(toEightBit(image, encoding), image.width, image.height, file);
        return;
    }
    TemporaryFile out(file);
    writePfm(out, image);
    out.commit();
}

void writeEightBitImage(const std::vector<std::uint8_t>& rgb, int width, int height,
                        const fs::path& file) {
    const std::optional<Format> format = formatOf(file);
    if (!format || *format == Format::Pfm)
        throw InputError(file.string() + ": 8-bit pixels are written as .png or .ppm");
    if (width <= 0 || height <= 0) failWrite(file, "the image is empty");
    if (rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
        throw std::logic_error("writeEightBitImage: byte count does not match width * height * 3");
    TemporaryFile out(file);
    if (*format == Format::Png) {
        writePng(out, rgb, width, height, file);
    } else {
        writePpm(out, rgb, width, height);
    }
    out.commit();
}

void writeTextFile(const std::string& text, const fs::path& file) {
    TemporaryFile out(file);
    out.write(text);
    out.commit();
}

}  // namespace umbra
