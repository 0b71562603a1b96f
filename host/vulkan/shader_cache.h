#pragma once
// The SPIR-V cache (README "Start-up cache"): compileComputeShader's and specializeSpirv's
// results kept on disk under a key of everything that decides them, so that a render of
// unchanged shaders skips glslang and SPIRV-Tools entirely.
#include <cstdint>
#include <string>
#include <vector>

#include "cache/disk_cache.h"
#include "vulkan/shader_compiler.h"

namespace umbra {

struct CachedSpirv {
    std::vector<std::uint32_t> spirv;
    bool hit = false;  // read from the cache, glslang not run
};

// compileComputeShader(sources, entry, defines) through `cache`: the entry stored under the
// key of every file of `sources` (ShaderSources::files), `entry`, the defines in order and
// compilerIdentity(), else a compile whose SPIR-V is then stored. Without a cache, or when
// reading or storing fails, it is a plain compile. Throws as compileComputeShader does; a
// shader that does not compile is never stored.
CachedSpirv compileComputeShaderCached(const ShaderSources& sources, const std::string& entry,
                                       const std::vector<ShaderDefine>& defines,
                                       const DiskCache* cache);

// specializeSpirv(spirv, values) through `cache`, as above: the entry stored under the key
// of the SPIR-V's hash, the values in order and specializerIdentity().
CachedSpirv specializeSpirvCached(const std::vector<std::uint32_t>& spirv,
                                  const std::vector<SpecializationValue>& values,
                                  const DiskCache* cache);

// The key of compileComputeShaderCached's entry, as text: what the cache compares, in full, before using an entry.
std::string spirvCacheKey(const ShaderSources& sources, const std::string& entry,
                          const std::vector<ShaderDefine>& defines);

}  // namespace umbra
