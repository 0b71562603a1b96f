#pragma once
// umbra's cache on disk (README "Start-up cache"): entries of bytes under a key, in one
// folder. An entry that is missing, unreadable, truncated, corrupt or made for another key
// reads as nothing, and a store that fails is dropped: the cache can only save work, never
// fail a render. Stores are atomic (a unique temporary file renamed over the entry), so
// processes storing the same entry at once leave one of their entries, whole.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace umbra {

// $UMBRA_CACHE_DIR if set, else $XDG_CACHE_HOME/umbra, else $HOME/.cache/umbra; nothing
// when none is set (an empty or, for XDG_CACHE_HOME, relative value counts as unset).
std::optional<std::filesystem::path> cacheFolderFromEnvironment();

// 128 bits of XXH3 over `bytes`, as 32 hexadecimal digits: names entries, and stands for a
// file's contents inside a key.
std::string hashHex(std::string_view bytes);
// The same over the pieces one after another, as if joined, without joining them.
std::string hashHex(std::span<const std::string_view> pieces);

// What the cache folder may hold before a store trims it (README "Start-up cache").
constexpr std::uintmax_t kCacheFolderBytes = std::uintmax_t(64) << 20;

class DiskCache {
public:
    // `capacity`: the bytes of entries the folder keeps (kCacheFolderBytes; tests set less).
    explicit DiskCache(std::filesystem::path folder, std::uintmax_t capacity = kCacheFolderBytes)
        : folder_(std::move(folder)), capacity_(capacity) {}

    // The entry `name` (a file name, e.g. "spirv-<hash>.bin") if it is whole and was stored
    // under exactly `key`. A hit marks the entry as used now.
    std::optional<std::vector<std::byte>> load(const std::string& name, std::string_view key) const;
    // Stores `payload` under `key` as entry `name`, creating the folder if needed, then trims
    // the folder. Returns whether it was stored.
    bool store(const std::string& name, std::string_view key,
               std::span<const std::byte> payload) const;

    const std::filesystem::path& folder() const { return folder_; }

private:
    // Once the folder's entries exceed the capacity, removes those used longest ago until they
    // fill at most three quarters of it, and temporaries that a process left an hour ago or
    // more. Only files that begin as an entry does are counted or removed: the folder may be
    // one the user named ($UMBRA_CACHE_DIR) and hold other files.
    void trim() const;

    std::filesystem::path folder_;
    std::uintmax_t capacity_;
};

}  // namespace umbra
