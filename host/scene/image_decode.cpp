#include "scene/image_decode.h"

#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

#include <jerror.h>
#include <jpeglib.h>
#include <png.h>

#include "base/errors.h"

namespace umbra {
namespace {

[[noreturn]] void refuse(const std::string& name, const std::string& why) {
    failInput(name, "cannot decode the texture: " + why);
}

void checkSize(std::uint64_t width, std::uint64_t height, const std::string& name) {
    if (width == 0 || height == 0) refuse(name, "it has no pixels");
    if (width > kMaxTextureSide || height > kMaxTextureSide || width * height > kMaxTextureTexels) {
        refuse(name, std::to_string(width) + "x" + std::to_string(height) +
                         " is larger than umbra's limit of " + std::to_string(kMaxTextureSide) +
                         " per side and 2^26 texels");
    }
}

TextureImage decodePng(std::string_view bytes, const std::string& name) {
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    // The simplified API never longjmps out: it reports through png.message.
    if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size()))
        refuse(name, png.message);
    const std::unique_ptr<png_image, void (*)(png_imagep)> release(&png, png_image_free);
    checkSize(png.width, png.height, name);
    png.format = PNG_FORMAT_RGBA;  // 8-bit sRGB, palette and grey expanded, alpha 255 if none
    TextureImage image;
    image.name = name;
    image.width = static_cast<int>(png.width);
    image.height = static_cast<int>(png.height);
    image.rgba.resize(std::size_t{png.width} * png.height * 4);
    if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr))
        refuse(name, png.message);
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
        if (width == 0 || height == 0 || width > kMaxTextureSide || height > kMaxTextureSide ||
            std::uint64_t{width} * height > kMaxTextureTexels) {
            std::snprintf(e.message, sizeof e.message, "%ux%u is larger than umbra's limit", width,
                          height);
            return false;
        }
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
