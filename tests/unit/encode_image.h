#pragma once
// PNG and JPEG files made in a test (stb_image_write), for the texture decoders and loaders.
#include <cstdint>
#include <string>
#include <vector>

namespace umbra::test {

// `pixels` holds width * height * channels bytes, row 0 at the top.
std::string encodePng(int width, int height, int channels, const std::vector<std::uint8_t>& pixels);
std::string encodeJpeg(int width, int height, int channels, const std::vector<std::uint8_t>& pixels);

}  // namespace umbra::test
