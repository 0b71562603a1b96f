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

    // Every file of the set, by name: the built-in ones, or each regular file of the folder
    // that can be read. A superset of what a compile reads, so a key made of them all
    // changes whenever the SPIR-V may (shader_cache.h).
    std::map<std::string, std::string> files() const;
    // The same set read once into memory (files()), described as before: a compile of the
    // snapshot reads exactly what a key made from its files() saw.
    ShaderSources snapshot() const;

private:
    std::optional<std::filesystem::path> folder_;
    std::optional<std::map<std::string, std::string>> snapshot_;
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

// What else decides the SPIR-V besides the sources, the entry and the defines: glslang's
// version and the target settings compileComputeShader uses, as one line of text.
std::string compilerIdentity();

// A specialization constant's id and the 32 bits of its value (a bool: 0 or 1).
struct SpecializationValue {
    std::uint32_t id = 0;
    std::uint32_t bits = 0;
};

// `spirv` with these specialization constants fixed and what they leave dead removed, by
// SPIRV-Tools: the constants frozen, every function inlined into the entry point, then
// constant propagation and dead-branch and dead-code elimination. For lavapipe, whose
// pipeline build inlines and processes the whole shader before its own passes drop the
// paths a scene does not use (README "Start-up cache"). Throws DeviceError if SPIRV-Tools
// fails, which would be a bug.
std::vector<std::uint32_t> specializeSpirv(const std::vector<std::uint32_t>& spirv,
                                           const std::vector<SpecializationValue>& values);

// What else decides specializeSpirv's result: SPIRV-Tools' version and the passes, as text.
std::string specializerIdentity();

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
