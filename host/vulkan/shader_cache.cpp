#include "vulkan/shader_cache.h"

#include <cstring>
#include <optional>

namespace umbra {

namespace {

constexpr std::uint32_t kSpirvMagic = 0x07230203;

// Appends one field of the key, length first, so that no two different lists of fields
// (a define's value holding "\n", a file named like a define) spell the same key.
void addField(std::string& key, const std::string& label, const std::string& value) {
    key += label + " " + std::to_string(value.size()) + ":" + value + "\n";
}

std::string keyOf(const ShaderSources& snapshot, const std::string& entry,
                  const std::vector<ShaderDefine>& defines) {
    std::string key = "umbra SPIR-V cache\n";
    addField(key, "compiler", compilerIdentity());
    addField(key, "entry", entry);
    for (const ShaderDefine& define : defines) {
        addField(key, "define", define.name);
        addField(key, "value", define.value);
    }
    // The files' hashes rather than their text: the key stays small, and a 128-bit hash
    // does not collide by accident.
    for (const auto& [name, text] : snapshot.files()) {
        addField(key, "file", name);
        addField(key, "xxh3-128", hashHex(text));
    }
    return key;
}

std::optional<std::vector<std::uint32_t>> spirvOf(const std::vector<std::byte>& payload) {
    if (payload.size() < 5 * sizeof(std::uint32_t) || payload.size() % sizeof(std::uint32_t)) {
        return std::nullopt;
    }
    std::vector<std::uint32_t> spirv(payload.size() / sizeof(std::uint32_t));
    std::memcpy(spirv.data(), payload.data(), payload.size());
    if (spirv[0] != kSpirvMagic) return std::nullopt;
    return spirv;
}

}  // namespace

std::string spirvCacheKey(const ShaderSources& sources, const std::string& entry,
                          const std::vector<ShaderDefine>& defines) {
    return keyOf(sources.snapshot(), entry, defines);
}

CachedSpirv compileComputeShaderCached(const ShaderSources& sources, const std::string& entry,
                                       const std::vector<ShaderDefine>& defines,
                                       const DiskCache* cache) {
    if (cache == nullptr) return {compileComputeShader(sources, entry, defines), false};
    // One read of the sources serves both the key and a compile on a miss, so that a file
    // edited in between cannot be stored under the key of its old text.
    const ShaderSources snapshot = sources.snapshot();
    const std::string key = keyOf(snapshot, entry, defines);
    const std::string name = "spirv-" + hashHex(key) + ".bin";
    if (const auto payload = cache->load(name, key)) {
        if (auto spirv = spirvOf(*payload)) return {std::move(*spirv), true};
    }
    CachedSpirv compiled{compileComputeShader(snapshot, entry, defines), false};
    cache->store(name, key, std::as_bytes(std::span(compiled.spirv)));
    return compiled;
}

}  // namespace umbra
