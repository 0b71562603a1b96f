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
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "base/errors.h"
#include "base/interruption.h"
#include "base/test_faults.h"

#include <png.h>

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

// The PNG as libpng writes it, and libpng's reason once it fails.
struct PngOutput {
    std::vector<std::uint8_t> bytes;
    char failure[128] = "";
};

// libpng reports a fatal error through its error function, which must not return: it jumps
// back to encodePng's setjmp. The reason is copied without allocating: nothing may throw
// through libpng's C code.
[[noreturn]] void pngFail(png_structp png, png_const_charp message) {
    auto* output = static_cast<PngOutput*>(png_get_error_ptr(png));
    std::snprintf(output->failure, sizeof output->failure, "%s", message);
    png_longjmp(png, 1);
}
void pngIgnoreWarning(png_structp, png_const_charp) {}
void pngNoFlush(png_structp) {}

// No exception may cross libpng's C code: a full memory becomes libpng's own error, raised
// outside the handler (a jump out of a catch handler would leak its exception).
void pngCollect(png_structp png, png_bytep data, png_size_t size) {
    auto* output = static_cast<PngOutput*>(png_get_io_ptr(png));
    bool full = false;
    try {
        output->bytes.insert(output->bytes.end(), data, data + size);
    } catch (const std::bad_alloc&) {
        full = true;
    }
    if (full) png_error(png, "not enough memory");
}

// 8-bit RGB rows, top first, into a PNG. zlib level 3 and the Sub filter on every row: 4x
// faster than libpng's defaults (level 6, a filter chosen per row) and than stb_image_write,
// which umbra used before, for files 15% larger than the defaults' and 20% smaller than
// stb's (the built-in scene at 640x480: 8 ms and 90 KB, against 28 ms and 77 KB, 33 ms and
// 112 KB).
bool encodePng(PngOutput& output, const std::vector<std::uint8_t>& rgb, int width, int height) {
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, &output, pngFail, pngIgnoreWarning);
    if (png == nullptr) {
        std::snprintf(output.failure, sizeof output.failure, "not enough memory");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (info == nullptr) {
        png_destroy_write_struct(&png, nullptr);
        std::snprintf(output.failure, sizeof output.failure, "not enough memory");
        return false;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_set_write_fn(png, &output, pngCollect, pngNoFlush);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 3);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_write_info(png, info);
    const std::size_t rowBytes = static_cast<std::size_t>(width) * 3;
    for (int y = 0; y < height; ++y) {
        png_write_row(png, rgb.data() + static_cast<std::size_t>(y) * rowBytes);
    }
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return true;
}

void writePng(TemporaryFile& out, const std::vector<std::uint8_t>& rgb, int width, int height,
              const fs::path& file) {
    PngOutput png;
    if (!encodePng(png, rgb, width, height)) {
        failWrite(file, std::string("PNG encoding failed: ") + png.failure);
    }
    out.write(png.bytes.data(), png.bytes.size());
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
