#include "encode_image.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

namespace umbra::test {
namespace {

void append(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<std::size_t>(size));
}

}  // namespace

std::string encodePng(int width, int height, int channels, const std::vector<std::uint8_t>& pixels) {
    std::string bytes;
    stbi_write_png_to_func(append, &bytes, width, height, channels, pixels.data(), width * channels);
    return bytes;
}

std::string encodeJpeg(int width, int height, int channels, const std::vector<std::uint8_t>& pixels) {
    std::string bytes;
    stbi_write_jpg_to_func(append, &bytes, width, height, channels, pixels.data(), 100);
    return bytes;
}

}  // namespace umbra::test
