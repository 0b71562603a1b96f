#include "regions/part.h"

#include <cstring>
#include <map>
#include <span>
#include <string_view>
#include <system_error>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "cache/disk_cache.h"
#include "image/write.h"
#include "scene/scene_files.h"

namespace umbra {

namespace fs = std::filesystem;

namespace {

// The sidecar's "umbra" value and version: what the file is, so that no other JSON file
// passes for one.
constexpr const char* kSidecarKind = "region";
constexpr int kSidecarVersion = 1;

// A part's image: its largest PFM, a 16384 x 16384 region, is 3 GiB.
constexpr ReadLimit kPartFileLimit{std::uintmax_t{4} << 30,
                                   "larger than 4 GiB, more than any part umbra writes"};
constexpr ReadLimit kSidecarLimit{std::uintmax_t{1} << 20, "larger than 1 MiB, not a sidecar"};

const std::map<Aov, std::string> kOutputNames = {
    {Aov::None, "color"},   {Aov::Depth, "depth"},   {Aov::Normal, "normal"},
    {Aov::Primitive, "primitive"}, {Aov::Shadow, "shadow"},
};

template <typename T>
void addBytes(std::string& bytes, std::span<const T> items) {
    // The count first, so that no two different lists of arrays hash the same.
    const std::uint64_t count = items.size();
    bytes.append(reinterpret_cast<const char*>(&count), sizeof count);
    bytes.append(reinterpret_cast<const char*>(items.data()), items.size_bytes());
}

}  // namespace

fs::path sidecarPath(const fs::path& image) {
    return fs::path(image.string() + ".json");
}

std::string renderFingerprint(const PackedScene& scene, Aov aov, Encoding encoding) {
    std::string bytes;
    gpu::SceneUniforms uniforms = scene.uniforms;
    uniforms.options = {};  // the backend's to fill (pack.h)
    addBytes(bytes, std::span<const gpu::SceneUniforms>(&uniforms, 1));
    addBytes(bytes, std::span(scene.spheres));
    addBytes(bytes, std::span(scene.planes));
    addBytes(bytes, std::span(scene.triangles));
    addBytes(bytes, std::span(scene.triangleAttributes));
    addBytes(bytes, std::span(scene.triangleTangents));
    addBytes(bytes, std::span(scene.materials));
    addBytes(bytes, std::span(scene.textures));
    addBytes(bytes, std::span(scene.texels));
    addBytes(bytes, std::span(scene.lights));
    bytes += kOutputNames.at(aov);
    bytes += encoding == Encoding::Srgb ? " srgb" : " linear";
    return hashHex(bytes);
}

void writePart(const Image& image, const fs::path& file, PartInfo info) {
    writeImage(image, file, info.encoding);
    info.imageHash = hashHex(readFileBounded(file, file.string(), kPartFileLimit));
    const nlohmann::ordered_json sidecar = {
        {"umbra", kSidecarKind},
        {"version", kSidecarVersion},
        {"render", info.render},
        {"width", info.width},
        {"height", info.height},
        {"region", {info.region.x, info.region.y, info.region.width, info.region.height}},
        {"output", kOutputNames.at(info.aov)},
        {"encoding", info.encoding == Encoding::Srgb ? "srgb" : "linear"},
        {"image", file.filename().string()},
        {"imageHash", info.imageHash},
        {"scene", info.scene},
        {"backend", info.backend},
        {"device", info.device},
        {"umbraVersion", info.umbraVersion},
    };
    try {
        writeTextFile(sidecar.dump(2) + "\n", sidecarPath(file));
    } catch (...) {
        // A part without its sidecar cannot be assembled; leave neither.
        std::error_code ignored;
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
    const std::string text = readFileBounded(file, name, kSidecarLimit);
    const nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
    if (json.is_discarded() || !json.is_object()) failInput(name, "not a region sidecar (not a JSON object)");
    if (json.value("umbra", "") != kSidecarKind) failInput(name, "not a region sidecar (no \"umbra\": \"region\")");
    if (json.value("version", 0) != kSidecarVersion) {
        failInput(name, "region sidecar version " + json.value("version", nlohmann::json()).dump() +
                            ", this umbra reads version " + std::to_string(kSidecarVersion));
    }
    PartInfo info;
    try {
        info.render = json.at("render").get<std::string>();
        info.width = json.at("width").get<int>();
        info.height = json.at("height").get<int>();
        const std::vector<int> region = json.at("region").get<std::vector<int>>();
        if (region.size() != 4) failInput(name, "\"region\" is not [x, y, width, height]");
        info.region = {region[0], region[1], region[2], region[3]};
        const std::string output = json.at("output").get<std::string>();
        bool known = false;
        for (const auto& [aov, outputName] : kOutputNames) {
            if (outputName == output) {
                info.aov = aov;
                known = true;
            }
        }
        if (!known) failInput(name, "unknown \"output\" " + quotedText(output));
        const std::string encoding = json.at("encoding").get<std::string>();
        if (encoding != "srgb" && encoding != "linear")
            failInput(name, "unknown \"encoding\" " + quotedText(encoding));
        info.encoding = encoding == "srgb" ? Encoding::Srgb : Encoding::Linear;
        info.imageHash = json.at("imageHash").get<std::string>();
        info.scene = json.value("scene", "");
        info.backend = json.value("backend", "");
        info.device = json.value("device", "");
        info.umbraVersion = json.value("umbraVersion", "");
    } catch (const nlohmann::json::exception& e) {
        failInput(name, std::string("not a region sidecar: ") + e.what());
    }
    const Region& r = info.region;
    if (info.width <= 0 || info.height <= 0 || r.x < 0 || r.y < 0 || r.width <= 0 ||
        r.height <= 0 || r.x >= info.width || r.y >= info.height || r.width > info.width - r.x ||
        r.height > info.height - r.y) {
        failInput(name, "region " + regionText(r) + " is not inside its " +
                            std::to_string(info.width) + "x" + std::to_string(info.height) +
                            " image");
    }
    return info;
}

}  // namespace umbra
