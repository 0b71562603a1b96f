#include "fuzz_files.h"

#include <unistd.h>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace umbra::fuzz {
namespace fs = std::filesystem;

std::vector<std::string_view> splitParts(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    while (parts.size() < kMaxExtraFiles) {
        const std::size_t stop = input.find(kFileSeparator, start);
        if (stop == std::string_view::npos) break;
        parts.push_back(input.substr(start, stop - start));
        start = stop + kFileSeparator.size();
    }
    parts.push_back(input.substr(start));
    return parts;
}

namespace {

struct Folder {
    fs::path path;
    Folder() {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/umbra-fuzz-XXXXXX";
        if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot make " + pattern);
        path = pattern;
    }
    ~Folder() {
        std::error_code error;
        fs::remove_all(path, error);
    }
};

void writeFile(const fs::path& path, std::string_view bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

const fs::path& workFolder() {
    static const Folder folder;
    return folder.path;
}

fs::path writeModelFolder(const std::vector<std::string_view>& parts,
                          const std::string& modelName) {
    const fs::path& folder = workFolder();
    for (const auto& entry : fs::directory_iterator(folder)) fs::remove_all(entry.path());
    const fs::path model = folder / modelName;
    writeFile(model, parts.empty() ? std::string_view{} : parts[0]);
    for (std::size_t i = 1; i < parts.size(); ++i) {
        writeFile(folder / std::to_string(i), parts[i]);
    }
    return model;
}

}  // namespace umbra::fuzz
