#include "cache/disk_cache.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>
#include <system_error>

#include <xxhash.h>

namespace umbra {

namespace {

namespace fs = std::filesystem;

// The entry format: a header of 32 bytes, then the key, then the payload. The header's
// numbers are little-endian whatever the host, so that a cache folder shared between
// machines reads as foreign, not as garbage.
//   0  magic "umbraC$\n"     12  key bytes (u32)      24  XXH3-64 of the payload (u64)
//   8  format version (u32)  16  payload bytes (u64)
constexpr std::array<char, 8> kMagic = {'u', 'm', 'b', 'r', 'a', 'C', '$', '\n'};
constexpr std::uint32_t kFormatVersion = 1;
constexpr std::size_t kHeaderBytes = 32;
// Larger than any entry umbra writes (a driver's pipeline cache is a few MiB at most); a
// file larger than this is not read at all.
constexpr std::uintmax_t kMaxEntryBytes = std::uintmax_t(256) << 20;

void putLittleEndian(std::vector<std::byte>& out, std::uint64_t value, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(std::byte((value >> (8 * i)) & 0xff));
}

std::uint64_t getLittleEndian(const std::byte* in, int bytes) {
    std::uint64_t value = 0;
    for (int i = 0; i < bytes; ++i) value |= std::uint64_t(in[i]) << (8 * i);
    return value;
}

std::uint64_t checksum(std::span<const std::byte> bytes) {
    return XXH3_64bits(bytes.data(), bytes.size());
}

// A non-empty value of `name`, if the environment has one.
std::optional<std::string> environment(const char* name) {
    const char* value = std::getenv(name);
    if (value == nullptr || *value == '\0') return std::nullopt;
    return std::string(value);
}

// The whole of `path` if it is a regular file of at most kMaxEntryBytes.
std::optional<std::vector<std::byte>> readSmallFile(const fs::path& path) {
    std::error_code error;
    if (!fs::is_regular_file(path, error)) return std::nullopt;
    const std::uintmax_t size = fs::file_size(path, error);
    if (error || size > kMaxEntryBytes) return std::nullopt;
    std::ifstream in(path, std::ios::binary);
    std::vector<std::byte> bytes(size);
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
    if (!in || in.gcount() != static_cast<std::streamsize>(size)) return std::nullopt;
    return bytes;
}

bool writeAll(int descriptor, std::span<const std::byte> bytes) {
    while (!bytes.empty()) {
        const ssize_t written = ::write(descriptor, bytes.data(), bytes.size());
        if (written < 0 && errno == EINTR) continue;
        if (written <= 0) return false;
        bytes = bytes.subspan(static_cast<std::size_t>(written));
    }
    return true;
}

}  // namespace

std::optional<fs::path> cacheFolderFromEnvironment() {
    if (const auto folder = environment("UMBRA_CACHE_DIR")) return fs::path(*folder);
    // The XDG base directory specification: a relative XDG_CACHE_HOME is to be ignored.
    if (const auto xdg = environment("XDG_CACHE_HOME"); xdg && fs::path(*xdg).is_absolute()) {
        return fs::path(*xdg) / "umbra";
    }
    if (const auto home = environment("HOME")) return fs::path(*home) / ".cache" / "umbra";
    return std::nullopt;
}

namespace {

std::string hexOf(const XXH128_hash_t& hash) {
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string hex;
    for (const std::uint64_t half : {hash.high64, hash.low64}) {
        for (int shift = 60; shift >= 0; shift -= 4) hex += kDigits[(half >> shift) & 0xf];
    }
    return hex;
}

}  // namespace

std::string hashHex(std::string_view bytes) {
    return hexOf(XXH3_128bits(bytes.data(), bytes.size()));
}

std::string hashHex(std::span<const std::string_view> pieces) {
    XXH3_state_t* state = XXH3_createState();
    if (state == nullptr) throw std::bad_alloc();
    XXH3_128bits_reset(state);
    for (const std::string_view piece : pieces)
        XXH3_128bits_update(state, piece.data(), piece.size());
    const XXH128_hash_t hash = XXH3_128bits_digest(state);
    XXH3_freeState(state);
    return hexOf(hash);
}

std::optional<std::vector<std::byte>> DiskCache::load(const std::string& name,
                                                      std::string_view key) const {
    const std::optional<std::vector<std::byte>> file = readSmallFile(folder_ / name);
    if (!file || file->size() < kHeaderBytes) return std::nullopt;
    const std::byte* header = file->data();
    if (std::memcmp(header, kMagic.data(), kMagic.size()) != 0 ||
        getLittleEndian(header + 8, 4) != kFormatVersion) {
        return std::nullopt;
    }
    const std::uint64_t keyBytes = getLittleEndian(header + 12, 4);
    const std::uint64_t payloadBytes = getLittleEndian(header + 16, 8);
    // Each length is checked on its own first, so that their sum cannot wrap around.
    const std::uint64_t rest = file->size() - kHeaderBytes;
    if (keyBytes != key.size() || keyBytes > rest || payloadBytes != rest - keyBytes) {
        return std::nullopt;
    }
    const std::byte* storedKey = header + kHeaderBytes;
    if (std::memcmp(storedKey, key.data(), key.size()) != 0) return std::nullopt;
    const std::span<const std::byte> payload(storedKey + keyBytes, payloadBytes);
    if (checksum(payload) != getLittleEndian(header + 24, 8)) return std::nullopt;
    // Used now, for trim(); a folder where that cannot be written keeps the older time.
    std::error_code error;
    fs::last_write_time(folder_ / name, fs::file_time_type::clock::now(), error);
    return std::vector<std::byte>(payload.begin(), payload.end());
}

bool DiskCache::store(const std::string& name, std::string_view key,
                      std::span<const std::byte> payload) const {
    if (key.size() > UINT32_MAX || kHeaderBytes + key.size() + payload.size() > kMaxEntryBytes) {
        return false;
    }
    std::vector<std::byte> entry(kMagic.size());
    std::memcpy(entry.data(), kMagic.data(), kMagic.size());
    putLittleEndian(entry, kFormatVersion, 4);
    putLittleEndian(entry, key.size(), 4);
    putLittleEndian(entry, payload.size(), 8);
    putLittleEndian(entry, checksum(payload), 8);
    const auto* keyBytes = reinterpret_cast<const std::byte*>(key.data());
    entry.insert(entry.end(), keyBytes, keyBytes + key.size());
    entry.insert(entry.end(), payload.begin(), payload.end());

    std::error_code error;
    fs::create_directories(folder_, error);
    if (error) return false;
    // mkstemp makes a name no other process or thread has, in the entry's own folder, so
    // that the rename below is atomic and replaces the entry whole or not at all.
    const fs::path target = folder_ / name;
    std::string temporary = target.string() + ".tmp-XXXXXX";
    const int descriptor = ::mkstemp(temporary.data());
    if (descriptor < 0) return false;
    const bool written = writeAll(descriptor, entry);
    const bool closed = ::close(descriptor) == 0;
    if (!written || !closed || std::rename(temporary.c_str(), target.c_str()) != 0) {
        ::unlink(temporary.c_str());
        return false;
    }
    trim();
    return true;
}

namespace {

// Whether the file begins with an entry's magic, or an entry's temporary's (they are written
// whole from the start, so a temporary that has a byte has the first eight).
bool beginsAsAnEntry(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::array<char, kMagic.size()> start{};
    in.read(start.data(), static_cast<std::streamsize>(start.size()));
    return in && start == kMagic;
}

// store()'s temporaries: the entry's name, ".tmp-" and mkstemp's six characters.
bool isTemporaryName(const fs::path& path) {
    const std::string name = path.filename().string();
    const std::size_t at = name.rfind(".tmp-");
    return at != std::string::npos && name.size() == at + 5 + 6;
}

struct CachedFile {
    fs::path path;
    std::uintmax_t bytes;
    fs::file_time_type used;
};

}  // namespace

void DiskCache::trim() const {
    std::error_code error;
    const auto now = fs::file_time_type::clock::now();
    std::vector<CachedFile> entries;
    std::uintmax_t total = 0;
    for (fs::directory_iterator it(folder_, error), end; !error && it != end; it.increment(error)) {
        std::error_code fileError;
        if (!it->is_regular_file(fileError)) continue;
        const fs::path& path = it->path();
        const std::uintmax_t bytes = it->file_size(fileError);
        const fs::file_time_type used = it->last_write_time(fileError);
        if (fileError) continue;
        if (isTemporaryName(path)) {
            // Another process may be writing it now; one that old was left by a crash (empty
            // if the process died before it wrote a byte). Never counted as an entry.
            const bool stale = now - used > std::chrono::hours(1);
            if (stale && (bytes == 0 || beginsAsAnEntry(path))) fs::remove(path, fileError);
            continue;
        }
        if (!beginsAsAnEntry(path)) continue;
        entries.push_back({path, bytes, used});
        total += bytes;
    }
    if (total <= capacity_) return;
    std::sort(entries.begin(), entries.end(),
              [](const CachedFile& a, const CachedFile& b) { return a.used < b.used; });
    const std::uintmax_t target = capacity_ / 4 * 3;
    for (const CachedFile& entry : entries) {
        if (total <= target) break;
        // Gone either way when there is no error: another process trimming at once took it.
        std::error_code fileError;
        fs::remove(entry.path, fileError);
        if (!fileError) total -= entry.bytes;
    }
}

}  // namespace umbra
