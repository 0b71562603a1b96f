// One policy for every file a loader reads: open without blocking (a FIFO would wait for a
// writer), look at what was opened rather than at the path (no race with a rename), refuse
// anything but a regular file, and stop a read at the limit whatever the size said.
#include "scene/scene_files.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/errors.h"

namespace umbra {
namespace {

// Closes the descriptor however the read ends.
struct OpenFile {
    int descriptor;
    ~OpenFile() {
        if (descriptor >= 0) ::close(descriptor);
    }
};

std::string errnoText(int error) {
    return std::generic_category().message(error);
}

}  // namespace

std::string readFileBounded(const std::filesystem::path& file, const std::string& name,
                            const ReadLimit& limit) {
    const auto refuse = [&](std::string_view reason) {
        failInput(name, "cannot read: " + std::string(reason));
    };
    const OpenFile open{::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
    if (open.descriptor < 0) refuse(errnoText(errno));
    struct stat status {};
    if (::fstat(open.descriptor, &status) != 0) refuse(errnoText(errno));
    if (S_ISDIR(status.st_mode)) refuse("is a directory");
    if (!S_ISREG(status.st_mode)) refuse("is not a regular file");
    if (static_cast<std::uintmax_t>(status.st_size) > limit.maxBytes) refuse(limit.tooLarge);

    std::string bytes;
    bytes.reserve(static_cast<std::size_t>(status.st_size));
    constexpr std::size_t kChunk = std::size_t{1} << 16;
    for (;;) {
        const std::size_t used = bytes.size();
        bytes.resize(used + kChunk);
        const ssize_t got = ::read(open.descriptor, bytes.data() + used, kChunk);
        if (got < 0 && errno == EINTR) {
            bytes.resize(used);
            continue;
        }
        if (got < 0) refuse(errnoText(errno));
        bytes.resize(used + static_cast<std::size_t>(got));
        if (got == 0) return bytes;
        if (bytes.size() > limit.maxBytes) refuse(limit.tooLarge);
    }
}

std::string lowercaseExtension(const std::filesystem::path& file) {
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension;
}

void failInput(const std::string& fileName, std::string_view what) {
    throw InputError(withoutControlCharacters(fileName + ": " + std::string(what)));
}

std::string quotedText(std::string_view text) {
    constexpr std::size_t kMaxShown = 60;
    constexpr char kHex[] = "0123456789abcdef";
    std::string shown = "\"";
    std::size_t i = 0;
    for (; i < text.size() && shown.size() <= kMaxShown; ++i) {
        const auto byte = static_cast<unsigned char>(text[i]);
        switch (byte) {
            case '"':
                shown += "\\\"";
                break;
            case '\\':
                shown += "\\\\";
                break;
            case '\n':
                shown += "\\n";
                break;
            case '\r':
                shown += "\\r";
                break;
            case '\t':
                shown += "\\t";
                break;
            default:
                if (byte < 0x20 || byte >= 0x7f) {
                    shown += "\\x";
                    shown += kHex[byte >> 4];
                    shown += kHex[byte & 0xf];
                } else {
                    shown += static_cast<char>(byte);
                }
        }
    }
    return shown + (i < text.size() ? "...\"" : "\"");
}

}  // namespace umbra
