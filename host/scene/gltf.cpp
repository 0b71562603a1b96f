// glTF 2.0 files through tinygltf 2.7.0: the model file and every file it names are read by
// scene_files.h's reader, and only inside the model's folder (tinygltf reads through the
// callbacks below and never decodes images). What tinygltf does not check before it uses it
// is checked first (precheck); the model it parsed goes to the scene builder, which checks
// the rest (README "Meshes").
#include "scene/gltf.h"

#define TINYGLTF_IMPLEMENTATION
#include "scene/tinygltf.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <new>
#include <set>
#include <string>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "scene/gltf_scene.h"
#include "scene/scene_files.h"

namespace umbra {
namespace {

namespace fs = std::filesystem;

// The extensions umbra implements (README "glTF conformance"; KHR_materials_volume for its
// thin-or-thick meaning only, its attenuation warned): a file that requires any other is
// refused, one that uses any other is warned about (gltf_materials.cpp).
const std::set<std::string> kImplementedExtensions = {
    "KHR_lights_punctual",        "KHR_materials_emissive_strength",
    "KHR_mesh_quantization",      "KHR_texture_transform",
    "KHR_materials_transmission", "KHR_materials_ior",
    "KHR_materials_unlit",        "KHR_materials_volume"};

// The refusal of a file named by the model that would bring more than the model's budget.
constexpr std::string_view kOverModelBudget =
    "larger than what is left of the 1 GiB limit for a model and its files";

// tinygltf ends lines with "\n" and may give several; the first non-empty one says it.
std::string firstLine(const std::string& text) {
    const std::size_t first = text.find_first_not_of("\r\n");
    if (first == std::string::npos) return "not a valid glTF file";
    const std::size_t stop = text.find_first_of("\r\n", first);
    return text.substr(first, stop == std::string::npos ? std::string::npos : stop - first);
}

// ---- Files the model names ------------------------------------------------------------------

// The files a model may read: regular files inside its folder (after symbolic links are
// followed), all of them together within kMaxModelBytes with the model file.
class ModelFolder {
public:
    ModelFolder(const fs::path& modelFile, std::uintmax_t modelBytes, const std::string& fileName)
        : fileName(fileName), budget(kMaxModelBytes - modelBytes) {
        std::error_code error;
        folder = fs::weakly_canonical(fs::absolute(modelFile, error).parent_path(), error);
    }

    const fs::path& path() const { return folder; }

    // tinygltf's check before a read: whether `name` is inside the folder; if not, the
    // refusal is kept for the message.
    bool allows(const std::string& name) {
        std::string why;
        if (!inside(name, why).empty()) return true;
        refusal = fileName + ": file " + quotedText(displayName(name)) + " " + why;
        return false;
    }

    // The bytes of the file `name` (absolute, or relative to the folder), or an InputError
    // "<model>: file "<name>" <why>".
    std::string read(const std::string& name) {
        std::string why;
        const fs::path path = inside(name, why);
        const std::string shown = "file " + quotedText(displayName(name));
        if (path.empty()) failInput(fileName, shown + " " + why);
        std::string bytes =
            readFileBounded(path, fileName + ": " + shown, ReadLimit{budget, kOverModelBudget});
        budget -= bytes.size();
        return bytes;
    }

    // The same for an image's URI, percent-decoded first (RFC 3986 §2.1); tinygltf's own URI
    // decoding would turn '+' into a space.
    std::string readUri(const std::string& uri) {
        std::string path;
        for (std::size_t i = 0; i < uri.size(); ++i) {
            if (uri[i] != '%') {
                path += uri[i];
                continue;
            }
            const auto hex = [](char c) {
                if (c >= '0' && c <= '9') return c - '0';
                if (c >= 'a' && c <= 'f') return c - 'a' + 10;
                if (c >= 'A' && c <= 'F') return c - 'A' + 10;
                return -1;
            };
            const int high = i + 2 < uri.size() ? hex(uri[i + 1]) : -1;
            const int low = i + 2 < uri.size() ? hex(uri[i + 2]) : -1;
            if (high < 0 || low < 0 || (high == 0 && low == 0)) {
                failInput(fileName, "image URI " + quotedText(uri) + " has a bad percent escape");
            }
            path += static_cast<char>(high * 16 + low);
            i += 2;
        }
        return read(path);
    }

    std::string refusal;  // the message of the last file refused inside tinygltf

private:
    // tinygltf also asks for names relative to the working directory: they mean the model's
    // folder.
    fs::path resolve(const std::string& name) const {
        const fs::path path(name);
        return path.is_absolute() ? path : folder / path;
    }

    // The file `name` means when it is inside the folder, else an empty path and `why`.
    fs::path inside(const std::string& name, std::string& why) const {
        std::error_code error;
        const fs::path path = fs::weakly_canonical(resolve(name), error);
        if (error) {
            why = error.message();
            return {};
        }
        const auto [end, rest] =
            std::mismatch(folder.begin(), folder.end(), path.begin(), path.end());
        if (end != folder.end()) {
            why = "is outside the model's folder";
            return {};
        }
        return path;
    }

    std::string displayName(const std::string& name) const {
        const fs::path path = resolve(name).lexically_normal();
        const fs::path relative = path.lexically_relative(folder);
        return relative.empty() ? name : relative.generic_string();
    }

    const std::string& fileName;
    fs::path folder;  // canonical
    std::uintmax_t budget;
};

bool folderFileExists(const std::string& name, void* user) {
    return static_cast<ModelFolder*>(user)->allows(name);
}

std::string keepPath(const std::string& name, void*) {
    return name;  // no ~ or $VAR
}

bool folderReadFile(std::vector<unsigned char>* out, std::string* err, const std::string& name,
                    void* user) {
    auto& folder = *static_cast<ModelFolder*>(user);
    try {
        const std::string bytes = folder.read(name);
        out->assign(bytes.begin(), bytes.end());
        return true;
    } catch (const InputError& error) {
        folder.refusal = error.what();
        if (err) *err = folder.refusal;
        return false;
    }
}

bool refuseWrite(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
    return false;
}

// tinygltf hands over the encoded bytes of each data-URI or buffer-view image; they are
// kept as they are, and the scene builder decodes those that materials use. Image files are
// read by the builder through ModelFolder::readUri.
bool keepEncodedImage(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
    if (size < 0) return false;
    image->image.assign(bytes, bytes + size);
    image->as_is = true;
    return true;
}

// ---- Checks tinygltf needs before it runs --------------------------------------------------

// The JSON text of a .gltf, or the JSON chunk of a .glb (empty when the container is
// malformed: tinygltf reports that).
std::string jsonText(const std::string& bytes, bool binary) {
    if (!binary) return bytes;
    if (bytes.size() < 20) return {};
    std::uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    if (length > bytes.size() - 20) return {};
    return bytes.substr(20, length);
}

std::uint64_t unsignedOr(const nlohmann::json& object, const char* key, std::uint64_t fallback) {
    const auto it = object.find(key);
    if (it == object.end() || !it->is_number_unsigned()) return fallback;
    return it->get<std::uint64_t>();
}

// README "Limits": tinygltf copies JSON values (extras, extensions) recursively, so arrays and
// objects nested far deeper than glTF's own structure would overflow the stack.
constexpr int kMaxJsonDepth = 512;

// Whether `json`'s arrays and objects nest deeper than kMaxJsonDepth (brackets inside strings
// do not count; the text need not be valid JSON).
bool nestsTooDeep(std::string_view json) {
    int depth = 0;
    bool inString = false;
    for (std::size_t i = 0; i < json.size(); ++i) {
        const char c = json[i];
        if (inString) {
            if (c == '\\') {
                ++i;
            } else if (c == '"') {
                inString = false;
            }
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth) return true;
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return false;
}

// tinygltf forms a pointer into a buffer for an image's bufferView before checking its
// range, and takes extensionsRequired without looking: both are checked here first, and
// nesting that its recursion could not take.
void precheck(const std::string& json, const std::string& fileName) {
    const auto fail = [&](const std::string& what) { failInput(fileName, what); };
    if (nestsTooDeep(json)) {
        fail("its JSON nests arrays and objects more than " + std::to_string(kMaxJsonDepth) +
             " deep");
    }
    const nlohmann::json root = nlohmann::json::parse(json, nullptr, false);
    if (!root.is_object()) return;  // tinygltf says what is wrong
    if (const auto it = root.find("extensionsRequired"); it != root.end() && it->is_array()) {
        for (const auto& name : *it) {
            if (name.is_string() && !kImplementedExtensions.count(name.get<std::string>())) {
                fail("requires the glTF extension " + quotedText(name.get<std::string>()) +
                     ", which umbra does not implement");
            }
        }
    }
    const auto images = root.find("images");
    if (images == root.end() || !images->is_array()) return;
    const auto views = root.find("bufferViews");
    const auto buffers = root.find("buffers");
    for (std::size_t i = 0; i < images->size(); ++i) {
        const auto& image = (*images)[i];
        if (!image.is_object() || !image.contains("bufferView")) continue;
        const std::uint64_t view = unsignedOr(image, "bufferView", ~std::uint64_t{0});
        const std::string where = "images[" + std::to_string(i) + "].bufferView";
        if (views == root.end() || !views->is_array() || view >= views->size() ||
            !(*views)[view].is_object()) {
            fail(where + " is not a buffer view of the file");
        }
        const auto& v = (*views)[view];
        const std::uint64_t buffer = unsignedOr(v, "buffer", ~std::uint64_t{0});
        if (buffers == root.end() || !buffers->is_array() || buffer >= buffers->size() ||
            !(*buffers)[buffer].is_object()) {
            fail(where + " names a buffer view whose buffer is not in the file");
        }
        const std::uint64_t offset = unsignedOr(v, "byteOffset", 0);
        const std::uint64_t size = unsignedOr(v, "byteLength", ~std::uint64_t{0});
        const std::uint64_t available = unsignedOr((*buffers)[buffer], "byteLength", 0);
        if (offset > available || size > available - offset) {
            fail(where + " points outside its buffer");
        }
    }
}

}  // namespace

bool implementsGltfExtension(const std::string& name) {
    return kImplementedExtensions.count(name) != 0;
}

GltfModel loadGltf(const std::filesystem::path& file, const Warnings& warn,
                   const GltfOptions& options) {
    const std::string fileName = file.string();
    const std::string extension = lowercaseExtension(file);
    const bool binary = extension == ".glb";

    const std::string bytes = readFileBounded(file, fileName, kModelFileLimit);
    ModelFolder folder(file, bytes.size(), fileName);

    tinygltf::Model model;
    try {
        precheck(jsonText(bytes, binary), fileName);
        tinygltf::TinyGLTF gltf;
        gltf.SetImageLoader(keepEncodedImage, nullptr);
        gltf.SetFsCallbacks(tinygltf::FsCallbacks{folderFileExists, keepPath, folderReadFile,
                                                  refuseWrite, &folder});
        std::string err;
        std::string warnings;
        const std::string baseDir = folder.path().string();
        const bool ok =
            binary ? gltf.LoadBinaryFromMemory(&model, &err, &warnings,
                                               reinterpret_cast<const unsigned char*>(bytes.data()),
                                               static_cast<unsigned int>(bytes.size()), baseDir)
                   : gltf.LoadASCIIFromString(&model, &err, &warnings, bytes.data(),
                                              static_cast<unsigned int>(bytes.size()), baseDir);
        if (!ok && !folder.refusal.empty())
            throw InputError(withoutControlCharacters(folder.refusal));
        if (!ok) failInput(fileName, firstLine(err));
    } catch (const InputError&) {
        throw;
    } catch (const std::bad_alloc&) {
        failInput(fileName, "not enough memory to read the model");
    } catch (const std::exception& e) {
        failInput(fileName, "not a valid glTF file: " + firstLine(e.what()));
    }
    for (const std::string& name : model.extensionsRequired) {
        if (!kImplementedExtensions.count(name)) {
            failInput(fileName, "requires the glTF extension " + quotedText(name) +
                                    ", which umbra does not implement");
        }
    }
    return buildGltfModel(model, fileName, warn,
                          [&folder](const std::string& uri) { return folder.readUri(uri); },
                          options);
}

}  // namespace umbra
