#pragma once
// Text compiled into the binary at build time (cmake/embed.cmake), so that umbra works from
// any folder: the default scene and the GLSL sources.
#include <span>
#include <string_view>

namespace umbra::embedded {

struct File {
    std::string_view name;  // the file name, without its folder
    std::string_view text;
};

std::span<const File> defaultSceneFiles();  // scenes/default.json
std::span<const File> shaderFiles();        // shaders/*.glsl, *.comp, layout.h

}  // namespace umbra::embedded
