#pragma once
// What the fuzz targets share (README "Fuzzing"): an input that stands for several files is
// split at kFileSeparator lines; the model and the files it names are written into a folder
// of this process's own, so the loaders read them as they read any model.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace umbra::fuzz {

// The line between the parts of an input: part 0 is the model (or scene), parts 1..4 are
// written as the files "1".."4" beside it, which the seeds' URIs, mtllib and map_Kd name.
inline constexpr std::string_view kFileSeparator = "\n%%umbra-fuzz-file%%\n";
inline constexpr std::size_t kMaxExtraFiles = 4;

// The parts of `data`: the first, then at most kMaxExtraFiles more (the rest stays in the last).
std::vector<std::string_view> splitParts(const std::uint8_t* data, std::size_t size);

// The folder of this process (made on first use, removed at exit), holding only `model` as
// `modelName` and parts[1..] as "1", "2", ...; files of an earlier input are removed first.
// Returns the model's path.
std::filesystem::path writeModelFolder(const std::vector<std::string_view>& parts,
                                       const std::string& modelName);

// The folder itself, for loaders that take a base folder.
const std::filesystem::path& workFolder();

}  // namespace umbra::fuzz
