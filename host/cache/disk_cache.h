#pragma once
// umbra's cache on disk (README "Start-up cache"): entries of bytes under a key, in one
// folder. An entry that is missing, unreadable, truncated, corrupt or made for another key
// reads as nothing, and a store that fails is dropped: the cache can only save work, never
// fail a render. Stores are atomic (a unique temporary file renamed over the entry), so
// processes storing the same entry at once leave one of their entries, whole.
#include <cstddef>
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

class DiskCache {
public:
    explicit DiskCache(std::filesystem::path folder) : folder_(std::move(folder)) {}

    // The entry `name` (a file name, e.g. "spirv-<hash>.bin") if it is whole and was stored
    // under exactly `key`.
    std::optional<std::vector<std::byte>> load(const std::string& name, std::string_view key) const;
    // Stores `payload` under `key` as entry `name`, creating the folder if needed. Returns
    // whether it was stored.
    bool store(const std::string& name, std::string_view key,
               std::span<const std::byte> payload) const;

    const std::filesystem::path& folder() const { return folder_; }

private:
    std::filesystem::path folder_;
};

}  // namespace umbra
