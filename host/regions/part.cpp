#include "regions/part.h"

#include <span>
#include <string_view>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "cache/disk_cache.h"
#include "image/write.h"

namespace umbra {

namespace fs = std::filesystem;

namespace {

// The sidecar's "umbra" value and version: what the file is, so that no other JSON file
// passes for one.
constexpr const char* kSidecarKind = "region";
constexpr int kSidecarVersion = 1;

constexpr ReadLimit kSidecarLimit{std::uintmax_t{1} << 20, "larger than 1 MiB, not a sidecar"};

// The bytes of an array, after its count: no two different lists of arrays hash the same.
template <typename T>
void addArray(std::vector<std::string_view>& pieces, std::vector<std::uint64_t>& counts,
              std::span<const T> items) {
    pieces.emplace_back(reinterpret_cast<const char*>(&counts.emplace_back(items.size())),
                        sizeof(std::uint64_t));
    pieces.emplace_back(reinterpret_cast<const char*>(items.data()), items.size_bytes());
}

// The sidecar's fields, each checked for its type: a wrong one is the sidecar's fault (exit 2).
class SidecarReader {
public:
    SidecarReader(const nlohmann::json& json, const std::string& name) : json_(json), name_(name) {}

    const nlohmann::json& field(const char* key) const {
        if (!json_.contains(key)) failInput(name_, std::string("no \"") + key + "\"");
        return json_.at(key);
    }
    std::string text(const char* key) const {
        const nlohmann::json& value = field(key);
        if (!value.is_string()) failInput(name_, std::string("\"") + key + "\" is not a string");
        return value.get<std::string>();
    }
    std::string optionalText(const char* key) const {
        return json_.contains(key) && json_.at(key).is_string() ? json_.at(key).get<std::string>()
                                                                : "";
    }
    long long integer(const nlohmann::json& value, const std::string& what) const {
        if (!value.is_number_integer()) failInput(name_, what + " is not an integer");
        return value.get<long long>();
    }
    long long integer(const char* key) const {
        return integer(field(key), std::string("\"") + key + "\"");
    }

private:
    const nlohmann::json& json_;
    const std::string& name_;
};

}  // namespace

fs::path sidecarPath(const fs::path& image) {
    return fs::path(image.string() + ".json");
}

std::string renderFingerprint(const PackedScene& scene, Aov aov, Encoding encoding,
                              const std::string& variant) {
    std::vector<std::string_view> pieces;
    std::vector<std::uint64_t> counts;
    counts.reserve(16);  // addArray points into it: no reallocation
    gpu::SceneUniforms uniforms = scene.uniforms;
    uniforms.options = {};  // the backend's to fill (pack.h)
    addArray(pieces, counts, std::span<const gpu::SceneUniforms>(&uniforms, 1));
    addArray(pieces, counts, std::span(scene.spheres));
    addArray(pieces, counts, std::span(scene.planes));
    addArray(pieces, counts, std::span(scene.triangles));
    addArray(pieces, counts, std::span(scene.triangleAttributes));
    addArray(pieces, counts, std::span(scene.triangleTangents));
    addArray(pieces, counts, std::span(scene.materials));
    addArray(pieces, counts, std::span(scene.textures));
    addArray(pieces, counts, std::span(scene.texels));
    addArray(pieces, counts, std::span(scene.lights));
    const std::string settings =
        outputName(aov) + (encoding == Encoding::Srgb ? " srgb " : " linear ") + variant;
    pieces.emplace_back(settings);
    return hashHex(std::span<const std::string_view>(pieces));
}

void writePart(const Image& image, const fs::path& file, PartInfo info) {
    const fs::path sidecar = sidecarPath(file);
    std::error_code ignored;
    fs::remove(sidecar, ignored);
    writeImage(image, file, info.encoding);
    try {
        info.imageHash = hashHex(readFileBounded(file, file.string(), kPartFileLimit));
        const nlohmann::ordered_json json = {
            {"umbra", kSidecarKind},
            {"version", kSidecarVersion},
            {"render", info.render},
            {"width", info.width},
            {"height", info.height},
            {"region", {info.region.x, info.region.y, info.region.width, info.region.height}},
            {"output", outputName(info.aov)},
            {"encoding", info.encoding == Encoding::Srgb ? "srgb" : "linear"},
            {"imageHash", info.imageHash},
            {"image", file.filename().string()},
            {"scene", info.scene},
            {"backend", info.backend},
            {"device", info.device},
            {"umbraVersion", info.umbraVersion},
        };
        // A file name need not be UTF-8; JSON text must be.
        writeTextFile(json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n",
                      sidecar);
    } catch (...) {
        // A part without its sidecar cannot be assembled; leave neither.
        fs::remove(file, ignored);
        throw;
    }
}

PartInfo readPartInfo(const fs::path& image) {
    const fs::path file = sidecarPath(image);
    const std::string name = file.string();
    std::error_code error;
    if (!fs::exists(file, error)) {
        throw InputError(image.string() + ": no region sidecar " + name +
                         " beside it (render parts with --region)");
    }
    const nlohmann::json json =
        nlohmann::json::parse(readFileBounded(file, name, kSidecarLimit), nullptr, false);
    if (json.is_discarded() || !json.is_object())
        failInput(name, "not a region sidecar (not a JSON object)");
    if (!json.contains("umbra") || json["umbra"] != kSidecarKind)
        failInput(name, "not a region sidecar (no \"umbra\": \"region\")");
    const SidecarReader read(json, name);
    if (read.integer("version") != kSidecarVersion) {
        failInput(name, "region sidecar version " + std::to_string(read.integer("version")) +
                            ", this umbra reads version " + std::to_string(kSidecarVersion));
    }

    PartInfo info;
    info.render = read.text("render");
    const long long width = read.integer("width");
    const long long height = read.integer("height");
    if (width < 1 || width > kMaxImageSize || height < 1 || height > kMaxImageSize) {
        failInput(name, "the image size " + std::to_string(width) + "x" + std::to_string(height) +
                            " is not in 1..16384 each");
    }
    info.width = static_cast<int>(width);
    info.height = static_cast<int>(height);
    const nlohmann::json& region = read.field("region");
    if (!region.is_array() || region.size() != 4)
        failInput(name, "\"region\" is not [x, y, width, height]");
    long long r[4];
    for (std::size_t i = 0; i < 4; ++i) {
        r[i] = read.integer(region[i], "\"region\"[" + std::to_string(i) + "]");
        if (r[i] < 0 || r[i] > kMaxImageSize) failInput(name, "\"region\" is outside the image");
    }
    info.region = {static_cast<int>(r[0]), static_cast<int>(r[1]), static_cast<int>(r[2]),
                   static_cast<int>(r[3])};
    if (!regionInside(info.region, info.width, info.height)) {
        failInput(name, "region " + regionText(info.region) + " is not inside its " +
                            std::to_string(info.width) + "x" + std::to_string(info.height) +
                            " image");
    }
    const std::string output = read.text("output");
    const std::optional<Aov> aov = aovNamed(output);
    if (!aov) failInput(name, "unknown \"output\" " + quotedText(output));
    info.aov = *aov;
    const std::string encoding = read.text("encoding");
    if (encoding != "srgb" && encoding != "linear")
        failInput(name, "unknown \"encoding\" " + quotedText(encoding));
    info.encoding = encoding == "srgb" ? Encoding::Srgb : Encoding::Linear;
    info.imageHash = read.text("imageHash");
    info.scene = read.optionalText("scene");
    info.backend = read.optionalText("backend");
    info.device = read.optionalText("device");
    info.umbraVersion = read.optionalText("umbraVersion");
    return info;
}

}  // namespace umbra
