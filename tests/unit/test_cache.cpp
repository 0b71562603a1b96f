// The start-up cache (README "Start-up cache"): host/cache's entries and their atomic
// stores, the SPIR-V cache's key, and renders through a cache that is cold, warm, corrupt,
// truncated, foreign (the pipeline cache's Vulkan header included), unusable or off.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "base/embedded.h"
#include "base/errors.h"
#include "cache/disk_cache.h"
#include "pack/pack.h"
#include "scene/scene.h"
#include "vulkan/shader_cache.h"
#include "vulkan/vulkan_renderer.h"

namespace umbra {
namespace {

namespace fs = std::filesystem;

std::vector<std::byte> bytes(const std::string& text) {
    std::vector<std::byte> out(text.size());
    std::memcpy(out.data(), text.data(), text.size());
    return out;
}

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

void writeFile(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

// Sets an environment variable for a test's duration (nullptr: unsets it).
class ScopedEnvironment {
public:
    ScopedEnvironment(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        if (value) {
            setenv(name, value, 1);
        } else {
            unsetenv(name);
        }
    }
    ~ScopedEnvironment() {
        if (old_) {
            setenv(name_.c_str(), old_->c_str(), 1);
        } else {
            unsetenv(name_.c_str());
        }
    }

private:
    std::string name_;
    std::optional<std::string> old_;
};

// A cache folder of the test's own, named by UMBRA_CACHE_DIR while the test runs; it
// does not exist until something stores into it.
class CacheFolder : public ::testing::Test {
protected:
    void SetUp() override {
        root_ = fs::temp_directory_path() /
                ("umbra-cache-" +
                 std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                 "-" + std::to_string(::getpid()));
        fs::remove_all(root_);
        fs::create_directories(root_);
        folder_ = root_ / "cache";
        environment_.emplace("UMBRA_CACHE_DIR", folder_.c_str());
    }
    void TearDown() override {
        environment_.reset();
        fs::remove_all(root_);
    }

    // The names of the folder's files starting with `prefix`, sorted.
    std::vector<std::string> entries(const std::string& prefix = "") const {
        std::vector<std::string> names;
        if (!fs::exists(folder_)) return names;
        for (const auto& entry : fs::directory_iterator(folder_)) {
            const std::string name = entry.path().filename().string();
            if (name.rfind(prefix, 0) == 0) names.push_back(name);
        }
        std::sort(names.begin(), names.end());
        return names;
    }

    fs::path root_;
    fs::path folder_;
    std::optional<ScopedEnvironment> environment_;
};

// ---- Where the cache is ---------------------------------------------------------------

TEST(CacheFolderFromEnvironment, UmbraCacheDirThenXdgCacheHomeThenHome) {
    ScopedEnvironment home("HOME", "/home/someone");
    {
        ScopedEnvironment dir("UMBRA_CACHE_DIR", "/tmp/mine");
        ScopedEnvironment xdg("XDG_CACHE_HOME", "/xdg");
        EXPECT_EQ(cacheFolderFromEnvironment(), fs::path("/tmp/mine"));
    }
    {
        ScopedEnvironment dir("UMBRA_CACHE_DIR", nullptr);
        ScopedEnvironment xdg("XDG_CACHE_HOME", "/xdg");
        EXPECT_EQ(cacheFolderFromEnvironment(), fs::path("/xdg/umbra"));
    }
    {
        ScopedEnvironment dir("UMBRA_CACHE_DIR", "");
        ScopedEnvironment xdg("XDG_CACHE_HOME", nullptr);
        EXPECT_EQ(cacheFolderFromEnvironment(), fs::path("/home/someone/.cache/umbra"));
    }
}

// The XDG base directory specification: a relative XDG_CACHE_HOME is ignored.
TEST(CacheFolderFromEnvironment, RelativeXdgCacheHomeOrNothingSet) {
    ScopedEnvironment dir("UMBRA_CACHE_DIR", nullptr);
    ScopedEnvironment xdg("XDG_CACHE_HOME", "relative");
    {
        ScopedEnvironment home("HOME", "/home/someone");
        EXPECT_EQ(cacheFolderFromEnvironment(), fs::path("/home/someone/.cache/umbra"));
    }
    ScopedEnvironment home("HOME", nullptr);
    EXPECT_EQ(cacheFolderFromEnvironment(), std::nullopt);
}

// ---- Entries --------------------------------------------------------------------------

TEST_F(CacheFolder, AStoredEntryLoadsBackUnderItsKeyOnly) {
    const DiskCache cache(folder_);
    EXPECT_EQ(cache.load("e.bin", "key"), std::nullopt);  // nothing there yet
    ASSERT_TRUE(cache.store("e.bin", "key", bytes("payload")));
    EXPECT_EQ(cache.load("e.bin", "key"), bytes("payload"));
    EXPECT_EQ(cache.load("e.bin", "kez"), std::nullopt);      // another key, same length
    EXPECT_EQ(cache.load("e.bin", "key2"), std::nullopt);     // another key, longer
    EXPECT_EQ(entries(), std::vector<std::string>{"e.bin"});  // no temporary file left
    ASSERT_TRUE(cache.store("e.bin", "key", {}));             // an empty payload is an entry
    EXPECT_EQ(cache.load("e.bin", "key"), std::vector<std::byte>{});
}

// Every way a file can be damaged reads as no entry: each shorter length, each single
// flipped bit (magic, version, lengths, checksum, key, payload), and a byte too many.
TEST_F(CacheFolder, TruncatedCorruptOrLongerEntriesReadAsNothing) {
    const DiskCache cache(folder_);
    ASSERT_TRUE(cache.store("e.bin", "the key", bytes("the payload")));
    const std::string whole = readFile(folder_ / "e.bin");
    ASSERT_EQ(whole.size(), 32u + 7u + 11u);
    for (std::size_t size = 0; size < whole.size(); ++size) {
        writeFile(folder_ / "e.bin", whole.substr(0, size));
        EXPECT_EQ(cache.load("e.bin", "the key"), std::nullopt) << size << " bytes";
    }
    for (std::size_t at = 0; at < whole.size(); ++at) {
        std::string flipped = whole;
        flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
        writeFile(folder_ / "e.bin", flipped);
        EXPECT_EQ(cache.load("e.bin", "the key"), std::nullopt) << "byte " << at;
    }
    writeFile(folder_ / "e.bin", whole + "x");
    EXPECT_EQ(cache.load("e.bin", "the key"), std::nullopt);
    writeFile(folder_ / "e.bin", whole);
    EXPECT_EQ(cache.load("e.bin", "the key"), bytes("the payload"));
}

TEST_F(CacheFolder, AFolderOrOtherNonFileIsNoEntry) {
    fs::create_directories(folder_ / "e.bin");
    const DiskCache cache(folder_);
    EXPECT_EQ(cache.load("e.bin", "key"), std::nullopt);
    EXPECT_FALSE(cache.store("e.bin", "key", bytes("x")));    // rename cannot replace a folder
    EXPECT_EQ(entries(), std::vector<std::string>{"e.bin"});  // and the temporary is gone
}

TEST_F(CacheFolder, AFolderThatCannotBeCreatedStoresNothing) {
    writeFile(root_ / "file", "not a folder");
    const DiskCache cache(root_ / "file" / "cache");
    EXPECT_FALSE(cache.store("e.bin", "key", bytes("x")));
    EXPECT_EQ(cache.load("e.bin", "key"), std::nullopt);
}

// ---- Trimming ---------------------------------------------------------------------------

// Sets a file's last use `hours` ago.
void usedHoursAgo(const fs::path& path, int hours) {
    fs::last_write_time(path, fs::file_time_type::clock::now() - std::chrono::hours(hours));
}

// A store that takes the entries past the capacity removes those used longest ago, down to
// three quarters of it; a hit counts as a use.
TEST_F(CacheFolder, AStoreTrimsTheEntriesUsedLongestAgo) {
    const std::string payload(1000, 'p');
    const std::uintmax_t entryBytes = 32 + 1 + payload.size();
    const DiskCache cache(folder_, 4 * entryBytes);
    for (const char* name : {"a.bin", "b.bin", "c.bin", "d.bin"}) {
        ASSERT_TRUE(cache.store(name, "k", bytes(payload)));
    }
    EXPECT_EQ(entries(), (std::vector<std::string>{"a.bin", "b.bin", "c.bin", "d.bin"}));
    usedHoursAgo(folder_ / "a.bin", 4);
    usedHoursAgo(folder_ / "b.bin", 3);
    usedHoursAgo(folder_ / "c.bin", 2);
    usedHoursAgo(folder_ / "d.bin", 1);
    ASSERT_TRUE(cache.load("a.bin", "k"));  // a is the newest used now
    ASSERT_TRUE(cache.store("e.bin", "k", bytes(payload)));
    // Five entries over a capacity of four: down to three (at most 3/4 of four), b and c gone.
    EXPECT_EQ(entries(), (std::vector<std::string>{"a.bin", "d.bin", "e.bin"}));
    EXPECT_EQ(cache.load("e.bin", "k"), bytes(payload));
}

// Files that are not entries are neither counted nor removed (UMBRA_CACHE_DIR may name a
// folder that holds them); a temporary an hour old is removed, a newer one kept.
TEST_F(CacheFolder, TrimmingKeepsOtherFilesAndNewTemporaries) {
    fs::create_directories(folder_);
    writeFile(folder_ / "notes.txt", std::string(5000, 'n'));
    usedHoursAgo(folder_ / "notes.txt", 100);
    const std::string magic = "umbraC$\n";
    writeFile(folder_ / "x.bin.tmp-OLD123", magic + std::string(100, 't'));
    usedHoursAgo(folder_ / "x.bin.tmp-OLD123", 2);
    writeFile(folder_ / "y.bin.tmp-NEW456", magic + std::string(100, 't'));
    writeFile(folder_ / "z.bin.tmp-EMPTY1", "");  // its process died before writing a byte
    usedHoursAgo(folder_ / "z.bin.tmp-EMPTY1", 2);
    writeFile(folder_ / "draft.tmp-abcdef", "the user's");  // named like one, not one
    usedHoursAgo(folder_ / "draft.tmp-abcdef", 2);
    const DiskCache cache(folder_, 2000);
    ASSERT_TRUE(cache.store("e.bin", "k", bytes(std::string(1000, 'p'))));
    EXPECT_EQ(entries(), (std::vector<std::string>{"draft.tmp-abcdef", "e.bin", "notes.txt",
                                                   "y.bin.tmp-NEW456"}));
}

// Eight threads store the same entry at once, each its own payload of its own length:
// what is left is one of them, whole, and no temporary file.
TEST_F(CacheFolder, ConcurrentStoresOfOneEntryLeaveOneWholeEntry) {
    const DiskCache cache(folder_);
    std::vector<std::vector<std::byte>> payloads;
    for (int i = 0; i < 8; ++i) {
        payloads.push_back(bytes(std::string(1000 + 37 * i, static_cast<char>('a' + i))));
    }
    std::vector<std::thread> threads;
    for (int i = 0; i < 8; ++i) {
        threads.emplace_back([&, i] {
            for (int round = 0; round < 25; ++round) cache.store("e.bin", "key", payloads[i]);
        });
    }
    for (std::thread& thread : threads) thread.join();
    const auto loaded = cache.load("e.bin", "key");
    ASSERT_TRUE(loaded.has_value());
    EXPECT_NE(std::find(payloads.begin(), payloads.end(), *loaded), payloads.end());
    EXPECT_EQ(entries(), std::vector<std::string>{"e.bin"});
}

// ---- The SPIR-V cache -------------------------------------------------------------------

TEST_F(CacheFolder, SecondCompileIsAHitWithIdenticalSpirv) {
    const DiskCache cache(folder_);
    const std::vector<std::uint32_t> plain =
        compileComputeShader(ShaderSources(), "raytrace.comp", {});
    const CachedSpirv first =
        compileComputeShaderCached(ShaderSources(), "raytrace.comp", {}, &cache);
    EXPECT_FALSE(first.hit);
    EXPECT_EQ(first.spirv, plain);
    ASSERT_EQ(entries("spirv-").size(), 1u);
    const CachedSpirv second =
        compileComputeShaderCached(ShaderSources(), "raytrace.comp", {}, &cache);
    EXPECT_TRUE(second.hit);
    EXPECT_EQ(second.spirv, plain);
    EXPECT_EQ(entries("spirv-").size(), 1u);
}

TEST_F(CacheFolder, ASecondSpecializationIsAHitAndAnotherShapeMisses) {
    const DiskCache cache(folder_);
    const std::vector<std::uint32_t> spirv =
        compileComputeShader(ShaderSources(), "raytrace.comp", {});
    const std::vector<SpecializationValue> shape = {{0, 8}, {1, 8}, {2, 0}, {3, 0}, {4, 1}};
    const CachedSpirv first = specializeSpirvCached(spirv, shape, &cache);
    EXPECT_FALSE(first.hit);
    EXPECT_EQ(first.spirv, specializeSpirv(spirv, shape));
    const CachedSpirv second = specializeSpirvCached(spirv, shape, &cache);
    EXPECT_TRUE(second.hit);
    EXPECT_EQ(second.spirv, first.spirv);
    std::vector<SpecializationValue> wider = shape;
    wider[0].bits = 16;
    EXPECT_FALSE(specializeSpirvCached(spirv, wider, &cache).hit);
    EXPECT_EQ(entries("spirv-").size(), 2u);
}

TEST_F(CacheFolder, AChangedOrAddedDefineMisses) {
    const DiskCache cache(folder_);
    const auto compile = [&](std::vector<ShaderDefine> defines) {
        return compileComputeShaderCached(ShaderSources(), "raytrace.comp", defines, &cache);
    };
    EXPECT_FALSE(compile({}).hit);
    EXPECT_FALSE(compile({ShaderDefine::parse("UMBRA_TEST=1")}).hit);
    EXPECT_FALSE(compile({ShaderDefine::parse("UMBRA_TEST=2")}).hit);
    EXPECT_FALSE(compile({ShaderDefine::parse("UMBRA_TEST=2"), ShaderDefine::parse("B")}).hit);
    EXPECT_TRUE(compile({ShaderDefine::parse("UMBRA_TEST=1")}).hit);
    EXPECT_EQ(entries("spirv-").size(), 4u);
}

// Every file of a --shader-dir is in the key, included or not: editing one misses.
TEST_F(CacheFolder, AChangedOrAddedSourceFileMisses) {
    const fs::path shaders = root_ / "shaders";
    fs::create_directories(shaders);
    for (const embedded::File& file : embedded::shaderFiles()) {
        writeFile(shaders / std::string(file.name), std::string(file.text));
    }
    const DiskCache cache(folder_);
    const auto compile = [&] {
        return compileComputeShaderCached(ShaderSources(shaders), "raytrace.comp", {}, &cache);
    };
    const CachedSpirv first = compile();
    EXPECT_FALSE(first.hit);
    EXPECT_TRUE(compile().hit);
    // The folder's text is the built-in text, but the key says where it came from only
    // through the files: the same files give the same key.
    EXPECT_EQ(spirvCacheKey(ShaderSources(shaders), "raytrace.comp", {}),
              spirvCacheKey(ShaderSources(), "raytrace.comp", {}));

    writeFile(shaders / "layout.h", readFile(shaders / "layout.h") + "\n// an edit\n");
    const CachedSpirv edited = compile();
    EXPECT_FALSE(edited.hit);
    EXPECT_EQ(edited.spirv, first.spirv);  // a comment changes no instruction
    writeFile(shaders / "notes.txt", "not included anywhere");
    EXPECT_FALSE(compile().hit);
    EXPECT_TRUE(compile().hit);
    EXPECT_EQ(entries("spirv-").size(), 3u);
}

TEST_F(CacheFolder, ACorruptTruncatedOrForeignSpirvEntryIsIgnoredAndRewritten) {
    const DiskCache cache(folder_);
    const std::vector<std::uint32_t> plain =
        compileComputeShader(ShaderSources(), "raytrace.comp", {});
    compileComputeShaderCached(ShaderSources(), "raytrace.comp", {}, &cache);
    ASSERT_EQ(entries("spirv-").size(), 1u);
    const fs::path entry = folder_ / entries("spirv-")[0];
    const std::string whole = readFile(entry);
    const std::string key = spirvCacheKey(ShaderSources(), "raytrace.comp", {});

    std::string corrupt = whole;
    corrupt[whole.size() / 2] = static_cast<char>(corrupt[whole.size() / 2] ^ 1);
    // A foreign entry: well formed, for this key, but not SPIR-V.
    const DiskCache other(root_ / "other");
    ASSERT_TRUE(other.store("foreign.bin", key, bytes("not SPIR-V, 4-aligned bytes.")));
    const std::string foreign = readFile(root_ / "other" / "foreign.bin");
    for (const std::string& damaged :
         {corrupt, whole.substr(0, whole.size() - 4), whole.substr(0, 20), std::string(),
          std::string(4096, '\xff'), foreign}) {
        writeFile(entry, damaged);
        const CachedSpirv recompiled =
            compileComputeShaderCached(ShaderSources(), "raytrace.comp", {}, &cache);
        EXPECT_FALSE(recompiled.hit) << damaged.size() << " bytes";
        EXPECT_EQ(recompiled.spirv, plain);
        EXPECT_EQ(readFile(entry), whole);  // rewritten whole
        EXPECT_TRUE(compileComputeShaderCached(ShaderSources(), "raytrace.comp", {}, &cache).hit);
    }
}

TEST_F(CacheFolder, AShaderThatDoesNotCompileIsNotStored) {
    const fs::path shaders = root_ / "shaders";
    fs::create_directories(shaders);
    writeFile(shaders / "raytrace.comp", "#version 450\nvoid main() { syntax error }\n");
    const DiskCache cache(folder_);
    EXPECT_THROW(compileComputeShaderCached(ShaderSources(shaders), "raytrace.comp", {}, &cache),
                 InputError);
    EXPECT_EQ(entries(), std::vector<std::string>{});
}

// ---- Renders through the cache --------------------------------------------------------

PackedScene smallDefaultScene() {
    Scene scene = defaultScene();
    scene.camera.width = 24;
    scene.camera.height = 16;
    scene.samples = 1;
    return pack(scene);
}

Image renderWith(bool cache) {
    GpuOptions options;
    options.validation = true;
    options.cache = cache;
    return VulkanRenderer(options).render(smallDefaultScene(), {});
}

// The entry's key and payload, read back from its file (disk_cache.cpp's format), so that
// a test can store a foreign payload under the very key umbra uses.
std::pair<std::string, std::string> keyAndPayload(const std::string& file) {
    std::uint32_t keyBytes = 0;
    std::memcpy(&keyBytes, file.data() + 12, 4);  // little-endian, as the hosts tested
    return {file.substr(32, keyBytes), file.substr(32 + keyBytes)};
}

TEST_F(CacheFolder, ARenderStoresTheSpirvAndThePipelineCacheAndRendersTheSameFromThem) {
    const Image uncached = renderWith(false);
    EXPECT_FALSE(fs::exists(folder_));  // --no-cache neither reads nor writes
    const Image first = renderWith(true);
    EXPECT_EQ(first.pixels, uncached.pixels);
    // The SPIR-V and, on lavapipe, the SPIR-V specialized to the scene's shape.
    ASSERT_EQ(entries("spirv-").size(), 2u);
    ASSERT_EQ(entries("pipeline-").size(), 1u);
    EXPECT_EQ(entries().size(), 3u);
    std::vector<std::string> files;
    for (const std::string& name : entries()) files.push_back(readFile(folder_ / name));
    EXPECT_EQ(renderWith(true).pixels, uncached.pixels);
    // Nothing new to store: the files are as they were.
    for (std::size_t i = 0; i < files.size(); ++i) {
        EXPECT_EQ(readFile(folder_ / entries()[i]), files[i]) << entries()[i];
    }
}

// Each damaged SPIR-V and pipeline cache file is ignored (the pipeline cache's Vulkan
// header checked by umbra before the driver sees it), the image is the same, and the
// files are whole again afterwards.
TEST_F(CacheFolder, CorruptTruncatedOrForeignCacheFilesStillRenderTheSameImage) {
    const Image expected = renderWith(true);
    const fs::path pipelineEntry = folder_ / entries("pipeline-")[0];
    const std::string pipeline = readFile(pipelineEntry);
    const auto parts = keyAndPayload(pipeline);
    const std::string& pipelineKey = parts.first;
    const std::string& pipelineData = parts.second;
    ASSERT_GE(pipelineData.size(), 32u);  // VkPipelineCacheHeaderVersionOne at least

    // Foreign pipeline data under umbra's key: another device's UUID, another version.
    const DiskCache other(root_ / "other");
    const auto foreignEntry = [&](std::size_t at) {
        std::string data = pipelineData;
        data[at] = static_cast<char>(data[at] ^ 0x5a);
        EXPECT_TRUE(other.store("f.bin", pipelineKey, bytes(data)));
        return readFile(root_ / "other" / "f.bin");
    };
    // The SPIR-V and the specialized SPIR-V, each damaged in turn.
    for (const std::string& name : entries("spirv-")) {
        const fs::path spirvEntry = folder_ / name;
        const std::string spirv = readFile(spirvEntry);
        const std::vector<std::pair<std::string, std::string>> damage = {
            {spirv.substr(0, spirv.size() / 2), pipeline.substr(0, pipeline.size() - 1)},
            {std::string(100, '\0'), std::string()},
            {spirv.substr(0, 40) + std::string(spirv.size() - 40, 'x'), foreignEntry(4)},
            {spirv, foreignEntry(8)},   // vendorID
            {spirv, foreignEntry(12)},  // deviceID
            {spirv, foreignEntry(20)},  // pipelineCacheUUID
            {spirv, foreignEntry(0)},   // headerSize
        };
        for (const auto& [spirvDamage, pipelineDamage] : damage) {
            writeFile(spirvEntry, spirvDamage);
            writeFile(pipelineEntry, pipelineDamage);
            EXPECT_EQ(renderWith(true).pixels, expected.pixels) << name;
            EXPECT_EQ(readFile(spirvEntry), spirv) << name;
            EXPECT_EQ(readFile(pipelineEntry), pipeline) << name;
        }
    }
}

TEST_F(CacheFolder, AnUnusableCacheFolderStillRenders) {
    writeFile(root_ / "file", "not a folder");
    const Image expected = renderWith(false);
    {
        ScopedEnvironment file("UMBRA_CACHE_DIR", (root_ / "file").c_str());
        EXPECT_EQ(renderWith(true).pixels, expected.pixels);
    }
    {
        ScopedEnvironment below("UMBRA_CACHE_DIR", (root_ / "file" / "cache").c_str());
        EXPECT_EQ(renderWith(true).pixels, expected.pixels);
    }
    {
        ScopedEnvironment none("UMBRA_CACHE_DIR", nullptr);
        ScopedEnvironment xdg("XDG_CACHE_HOME", nullptr);
        ScopedEnvironment home("HOME", nullptr);
        EXPECT_EQ(renderWith(true).pixels, expected.pixels);
    }
    EXPECT_EQ(readFile(root_ / "file"), "not a folder");
}

}  // namespace
}  // namespace umbra
