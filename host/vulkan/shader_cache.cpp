#include "vulkan/shader_cache.h"

#include <cstring>
#include <span>
#include <string_view>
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

// The SPIR-V of the cache entry `name` under `key`, else `make()`'s, then stored there.
template <typename Make>
CachedSpirv loadOrMake(const DiskCache& cache, const std::string& key, Make make) {
    const std::string name = "spirv-" + hashHex(key) + ".bin";
    if (const auto payload = cache.load(name, key)) {
        if (auto spirv = spirvOf(*payload)) return {std::move(*spirv), true};
    }
    CachedSpirv made{make(), false};
    cache.store(name, key, std::as_bytes(std::span(made.spirv)));
    return made;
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
    return loadOrMake(*cache, keyOf(snapshot, entry, defines),
                      [&] { return compileComputeShader(snapshot, entry, defines); });
}

CachedSpirv specializeSpirvCached(const std::vector<std::uint32_t>& spirv,
                                  const std::vector<SpecializationValue>& values,
                                  const DiskCache* cache) {
    if (cache == nullptr) return {specializeSpirv(spirv, values), false};
    std::string key = "umbra specialized SPIR-V\n";
    addField(key, "specializer", specializerIdentity());
    const std::string_view words(reinterpret_cast<const char*>(spirv.data()),
                                 spirv.size() * sizeof(std::uint32_t));
    addField(key, "spirv xxh3-128", hashHex(words));
    for (const SpecializationValue& value : values) {
        addField(key, "constant " + std::to_string(value.id), std::to_string(value.bits));
    }
    return loadOrMake(*cache, key, [&] { return specializeSpirv(spirv, values); });
}

}  // namespace umbra
