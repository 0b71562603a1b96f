#pragma once
// Run-time GLSL → SPIR-V with glslang (DESIGN.md "Vulkan"): the sources built into the
// binary, or those of a folder (--shader-dir), with preprocessor definitions (--define).
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace umbra {

// Where the GLSL comes from: the copies built into the binary, or a folder.
class ShaderSources {
public:
    ShaderSources() = default;  // the built-in shaders
    explicit ShaderSources(std::filesystem::path folder);

    // The text of `name` ("raytrace.comp", "layout.h"), or nothing if there is no such file.
    std::optional<std::string> read(const std::string& name) const;
    // Where `name` is, for messages.
    std::string describe(const std::string& name) const;

private:
    std::optional<std::filesystem::path> folder_;
};

// "NAME" or "NAME=VALUE" (cli.md --define). Throws InputError for a malformed one.
struct ShaderDefine {
    std::string name;
    std::string value;
    static ShaderDefine parse(const std::string& text);
};

// Compiles the compute shader `entry` (e.g. "raytrace.comp") for Vulkan 1.1, resolving
// #include "x" from the same sources. Throws InputError with one line naming the file, the
// line and glslang's message when it does not compile.
std::vector<std::uint32_t> compileComputeShader(const ShaderSources& sources,
                                                const std::string& entry,
                                                const std::vector<ShaderDefine>& defines);

// Where glslang put a member of the shader's buffers and uniforms: `offset` inside its
// struct, `stride` of the array it is in (0 if none). Names as glslang reflects them:
// "spheres.centerRadius", "scene.image", "tile.origin". Only members the shader uses appear.
struct ShaderMember {
    int offset = 0;
    int stride = 0;
};
std::map<std::string, ShaderMember> reflectShaderMembers(const ShaderSources& sources,
                                                         const std::string& entry,
                                                         const std::vector<ShaderDefine>& defines);

}  // namespace umbra
