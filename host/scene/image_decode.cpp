#include "scene/image_decode.h"

#include <csetjmp>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <jerror.h>
#include <jpeglib.h>
#include <png.h>

#include "base/errors.h"

namespace umbra {
namespace {

[[noreturn]] void refuse(const std::string& name, const std::string& why) {
    failInput(name, "cannot decode the texture: " + why);
}

// Whether a texture of width x height is within scene_files.h's bounds; if not, why.
bool sizeAllowed(std::uint64_t width, std::uint64_t height, char* why, std::size_t size) {
    if (width == 0 || height == 0) {
        std::snprintf(why, size, "it has no pixels");
        return false;
    }
    if (width > kMaxTextureSide || height > kMaxTextureSide || width * height > kMaxTextureTexels) {
        std::snprintf(why, size,
                      "%llux%llu is larger than umbra's limit of %d per side and 2^26 texels",
                      static_cast<unsigned long long>(width),
                      static_cast<unsigned long long>(height), kMaxTextureSide);
        return false;
    }
    return true;
}

// libpng reports fatal errors through its error function, which must not return: it jumps
// back to decodePngInto, whose frame holds nothing that needs destroying (what does lives
// here, in the caller's frame).
struct PngSource {
    std::string_view bytes;
    std::size_t offset = 0;
    std::vector<unsigned char*> rows;  // here, not in decodePngInto's frame that longjmp returns to
    char message[256] = {};
};

void pngError(png_structp png, png_const_charp message) {
    auto* source = static_cast<PngSource*>(png_get_error_ptr(png));
    std::snprintf(source->message, sizeof source->message, "%s", message);
    png_longjmp(png, 1);
}

void pngWarning(png_structp, png_const_charp) {}

void pngRead(png_structp png, png_bytep out, png_size_t size) {
    auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
    if (size > source->bytes.size() - source->offset) png_error(png, "the data ends early");
    std::memcpy(out, source->bytes.data() + source->offset, size);
    source->offset += size;
}

// False with `source.message` set when the data is malformed or too large. The samples are
// taken as they are stored: glTF 2.0 (§3.8.4.3) says a PNG's colour-space chunks (gAMA, sRGB,
// iCCP) must be ignored, and shading.md §3a decodes every 8-bit channel itself. 16-bit
// channels are reduced to 8 bits first, rounding, (c * 255 + 32767) / 65535, which is what
// png_set_scale_16 computes; palettes, low bit depths, grey and tRNS expand to RGBA.
bool decodePngInto(PngSource& source, TextureImage& image) {
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &source, pngError, pngWarning);
    if (png == nullptr) {
        std::snprintf(source.message, sizeof source.message, "not enough memory");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (info == nullptr) {
        png_destroy_read_struct(&png, nullptr, nullptr);
        std::snprintf(source.message, sizeof source.message, "not enough memory");
        return false;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        return false;
    }
    png_set_read_fn(png, &source, pngRead);
    png_read_info(png, info);
    const png_uint_32 width = png_get_image_width(png, info);
    const png_uint_32 height = png_get_image_height(png, info);
    // Checked from the header, before libpng allocates its row buffers.
    if (!sizeAllowed(width, height, source.message, sizeof source.message)) {
        png_destroy_read_struct(&png, &info, nullptr);
        return false;
    }
    const int colourType = png_get_color_type(png, info);
    png_set_expand(png);  // palette to RGB, grey below 8 bits to 8, tRNS to alpha
    png_set_scale_16(png);
    if (colourType == PNG_COLOR_TYPE_GRAY || colourType == PNG_COLOR_TYPE_GRAY_ALPHA)
        png_set_gray_to_rgb(png);
    if ((colourType & PNG_COLOR_MASK_ALPHA) == 0) png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    if (png_get_rowbytes(png, info) != std::size_t{width} * 4) {
        png_error(png, "unexpected row layout");
    }
    image.width = static_cast<int>(width);
    image.height = static_cast<int>(height);
    // png_error longjmps: never from inside a catch handler, whose exception would leak.
    bool allocated = true;
    try {
        image.rgba.resize(std::size_t{width} * height * 4);
        source.rows.resize(height);
    } catch (...) {
        allocated = false;
    }
    if (!allocated) png_error(png, "not enough memory");
    for (png_uint_32 y = 0; y < height; ++y)
        source.rows[y] = image.rgba.data() + std::size_t{y} * width * 4;
    png_read_image(png, source.rows.data());
    png_read_end(png, nullptr);
    png_destroy_read_struct(&png, &info, nullptr);
    return true;
}

// README "Limits": libpng allocates a text or profile chunk by the length in its header
// before reading it (a 342-byte file claimed a 2 GB iTXt chunk), so every chunk up to IEND
// must fit in what follows its header: length, type, data and CRC.
void checkPngChunkLengths(std::string_view bytes, const std::string& name) {
    std::size_t at = 8;
    while (bytes.size() - at >= 8) {
        std::uint32_t length = 0;
        for (std::size_t i = 0; i < 4; ++i) {
            length = length << 8 | static_cast<unsigned char>(bytes[at + i]);
        }
        const std::string_view type = bytes.substr(at + 4, 4);
        if (length > bytes.size() - at - 8 || bytes.size() - at - 8 - length < 4) {
            refuse(name, "its " + quotedText(type) + " chunk claims " + std::to_string(length) +
                             " bytes, more than the file holds");
        }
        if (type == "IEND") return;
        at += std::size_t{12} + length;
    }
}

TextureImage decodePng(std::string_view bytes, const std::string& name) {
    checkPngChunkLengths(bytes, name);
    PngSource source;
    source.bytes = bytes;
    TextureImage image;
    image.name = name;
    if (!decodePngInto(source, image)) refuse(name, source.message);
    return image;
}

// libjpeg reports fatal errors through error_exit, which must not return: it jumps back to
// decodeJpegInto, whose frames hold nothing that needs destroying.
struct JpegErrors {
    jpeg_error_mgr manager;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
    bool truncated;  // libjpeg's warning that the data ended early (it pads with grey)
};

void jpegErrorExit(j_common_ptr info) {
    auto* errors = reinterpret_cast<JpegErrors*>(info->err);
    info->err->format_message(info, errors->message);
    std::longjmp(errors->jump, 1);
}

// libjpeg goes on after a warning; the one that means missing pixels makes umbra refuse.
void jpegWarning(j_common_ptr info, int level) {
    if (level < 0 && info->err->msg_code == JWRN_JPEG_EOF) {
        reinterpret_cast<JpegErrors*>(info->err)->truncated = true;
    }
}

// False with `errors.message` set when the data is malformed; `image` is sized by `allocate`.
bool decodeJpegInto(std::string_view bytes, TextureImage& image, JpegErrors& errors,
                    bool (*allocate)(TextureImage&, unsigned, unsigned, JpegErrors&)) {
    jpeg_decompress_struct info;
    info.err = jpeg_std_error(&errors.manager);
    errors.manager.error_exit = jpegErrorExit;
    errors.manager.emit_message = jpegWarning;
    if (setjmp(errors.jump)) {
        jpeg_destroy_decompress(&info);
        return false;
    }
    jpeg_create_decompress(&info);
    jpeg_mem_src(&info, reinterpret_cast<const unsigned char*>(bytes.data()),
                 static_cast<unsigned long>(bytes.size()));
    jpeg_read_header(&info, TRUE);
    // Sized from the header, before libjpeg allocates its own buffers for that size.
    if (!allocate(image, info.image_width, info.image_height, errors)) {
        jpeg_destroy_decompress(&info);
        return false;
    }
    info.out_color_space = JCS_EXT_RGBA;
    jpeg_start_decompress(&info);
    while (info.output_scanline < info.output_height) {
        JSAMPROW row =
            image.rgba.data() + std::size_t{info.output_scanline} * info.output_width * 4;
        jpeg_read_scanlines(&info, &row, 1);
    }
    jpeg_finish_decompress(&info);
    jpeg_destroy_decompress(&info);
    if (errors.truncated) {
        std::snprintf(errors.message, sizeof errors.message, "the data ends before the last pixel");
        return false;
    }
    return true;
}

TextureImage decodeJpeg(std::string_view bytes, const std::string& name) {
    TextureImage image;
    image.name = name;
    JpegErrors errors{};
    const auto allocate = [](TextureImage& out, unsigned width, unsigned height,
                             JpegErrors& e) noexcept {
        if (!sizeAllowed(width, height, e.message, sizeof e.message)) return false;
        try {
            out.rgba.resize(std::size_t{width} * height * 4);
        } catch (...) {
            std::snprintf(e.message, sizeof e.message, "not enough memory");
            return false;
        }
        out.width = static_cast<int>(width);
        out.height = static_cast<int>(height);
        return true;
    };
    if (!decodeJpegInto(bytes, image, errors, allocate)) refuse(name, errors.message);
    return image;
}

}  // namespace

TextureImage decodeImage(std::string_view bytes, const std::string& name) {
    constexpr std::string_view pngSignature("\x89PNG\r\n\x1a\n", 8);
    constexpr std::string_view jpegSignature("\xff\xd8\xff", 3);
    if (bytes.starts_with(pngSignature)) return decodePng(bytes, name);
    if (bytes.starts_with(jpegSignature)) return decodeJpeg(bytes, name);
    refuse(name, "not a PNG or JPEG file");
}

}  // namespace umbra
