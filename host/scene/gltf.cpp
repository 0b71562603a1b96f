// glTF 2.0 through tinygltf 2.7.0, which parses the JSON and loads the buffers but checks
// neither indices nor byte ranges: every accessor, buffer view, buffer, node, mesh, material
// and index is checked here before it is used, so any file is either a model or one
// InputError naming it (README "Meshes"). tinygltf only reads files through the callbacks
// below (regular files inside the model's folder), and never decodes images.
#include "scene/gltf.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <system_error>
#include <tuple>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wuseless-cast"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wnull-dereference"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wcast-qual"
#pragma GCC diagnostic ignored "-Wduplicated-branches"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>
#pragma GCC diagnostic pop

#include "base/errors.h"
#include "scene/framing.h"
#include "scene/image_decode.h"
#include "scene/obj.h"

namespace umbra {
namespace {

namespace fs = std::filesystem;

// Extensions that change nothing umbra would get wrong: a file that requires any other is
// refused.
const std::set<std::string> kImplementedExtensions = {
    "KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_mesh_quantization"};

// A bound on node instances (a file may reuse a subtree many times) and on elements.
constexpr std::size_t kMaxNodeInstances = std::size_t{1} << 20;
constexpr std::size_t kMaxAccessorCount = std::size_t{1} << 26;

std::string oneLine(std::string text) {
    const std::size_t end = text.find_first_of("\r\n");
    if (end != std::string::npos) {
        // tinygltf ends lines with "\n" and may add more; the first non-empty one says it.
        std::size_t first = text.find_first_not_of("\r\n");
        if (first == std::string::npos) return "invalid glTF";
        const std::size_t stop = text.find_first_of("\r\n", first);
        text = text.substr(first, stop == std::string::npos ? std::string::npos : stop - first);
    }
    return withoutControlCharacters(std::move(text));
}

std::string quoted(const std::string& text) {
    constexpr std::size_t kMaxShown = 60;
    std::string shown = text.substr(0, kMaxShown);
    return "\"" + oneLine(shown) + (text.size() > kMaxShown ? "...\"" : "\"");
}

// ---- Files --------------------------------------------------------------------------------

std::string readWhole(const fs::path& file, std::uintmax_t limit, std::string& reason) {
    std::error_code error;
    if (!fs::is_regular_file(file, error)) {
        reason = fs::exists(file, error) ? "is not a regular file" : "does not exist";
        return {};
    }
    const std::uintmax_t size = fs::file_size(file, error);
    if (error || size > limit) {
        reason = error ? error.message() : "is larger than 1 GiB, the limit for a model file";
        return {};
    }
    errno = 0;
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        reason = errno != 0 ? std::generic_category().message(errno) : "cannot open";
        return {};
    }
    std::string text(static_cast<std::size_t>(size), '\0');
    in.read(text.data(), static_cast<std::streamsize>(size));
    if (static_cast<std::uintmax_t>(in.gcount()) != size) {
        reason = "read error";
        return {};
    }
    return text;
}

// tinygltf's view of the file system: only regular files inside `folder`.
struct FileGuard {
    fs::path folder;  // canonical
    std::uintmax_t budget = kMaxModelBytes;
    std::string refusal;  // why the last refused file was refused

    // tinygltf also asks for names relative to the working directory: they mean the model's
    // folder.
    fs::path resolve(const std::string& name) const {
        const fs::path path(name);
        return path.is_absolute() ? path : folder / path;
    }

    bool allowed(const std::string& name, std::string& reason) const {
        std::error_code error;
        const fs::path path = fs::weakly_canonical(resolve(name), error);
        if (error) {
            reason = error.message();
            return false;
        }
        const auto [end, rest] =
            std::mismatch(folder.begin(), folder.end(), path.begin(), path.end());
        if (end != folder.end()) {
            reason = "is outside the model's folder";
            return false;
        }
        if (!fs::is_regular_file(path, error)) {
            reason = fs::exists(path, error) ? "is not a regular file" : "does not exist";
            return false;
        }
        return true;
    }
};

std::string displayName(const std::string& absolute, const FileGuard& guard) {
    const fs::path path = guard.resolve(absolute).lexically_normal();
    const fs::path relative = path.lexically_relative(guard.folder);
    return relative.empty() ? absolute : relative.generic_string();
}

bool guardFileExists(const std::string& name, void* user) {
    auto& guard = *static_cast<FileGuard*>(user);
    std::string reason;
    if (guard.allowed(name, reason)) return true;
    guard.refusal = "file " + quoted(displayName(name, guard)) + " " + reason;
    return false;
}

std::string guardExpandPath(const std::string& name, void*) {
    return name;
}  // no ~ or $VAR

bool guardReadFile(std::vector<unsigned char>* out, std::string* err, const std::string& name,
                   void* user) {
    auto& guard = *static_cast<FileGuard*>(user);
    std::string reason;
    if (!guard.allowed(name, reason)) {
        guard.refusal = "file " + quoted(displayName(name, guard)) + " " + reason;
        if (err) *err = guard.refusal;
        return false;
    }
    const std::string data =
        readWhole(fs::weakly_canonical(guard.resolve(name)), guard.budget, reason);
    if (!reason.empty()) {
        guard.refusal = "file " + quoted(displayName(name, guard)) + " " + reason;
        if (err) *err = guard.refusal;
        return false;
    }
    guard.budget -= data.size();
    out->assign(data.begin(), data.end());
    return true;
}

bool refuseWrite(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
    return false;
}

// tinygltf hands over the encoded bytes of each data-URI or buffer-view image; they are
// kept as they are, and the Loader decodes those that materials use. Image files are read
// by the Loader itself (tinygltf's URI decoding turns '+' into a space).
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

// tinygltf forms a pointer into a buffer for an image's bufferView before checking its
// range, and takes extensionsRequired without looking: both are checked here first.
void precheck(const std::string& json, const std::string& fileName) {
    const auto fail = [&](const std::string& what) -> void {
        throw InputError(oneLine(fileName + ": " + what));
    };
    const nlohmann::json root = nlohmann::json::parse(json, nullptr, false);
    if (!root.is_object()) return;  // tinygltf says what is wrong
    if (const auto it = root.find("extensionsRequired"); it != root.end() && it->is_array()) {
        for (const auto& name : *it) {
            if (name.is_string() && !kImplementedExtensions.count(name.get<std::string>())) {
                fail("requires the glTF extension " + quoted(name.get<std::string>()) +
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

// ---- Reading accessors -------------------------------------------------------------------

class Reader {
public:
    Reader(const tinygltf::Model& model, const std::string& fileName)
        : model(model), fileName(fileName) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(oneLine(fileName + ": " + what));
    }

    // The accessor's elements as `components` numbers each (normalized integers mapped to
    // [0, 1] or [-1, 1]), sparse substitution applied. `what` names it in messages.
    std::vector<double> floats(int index, int components, const std::string& what) const {
        const tinygltf::Accessor& accessor = checkedAccessor(index, what);
        const std::string name = "accessor " + std::to_string(index) + " (" + what + ")";
        if (componentsOf(accessor.type) != components) {
            fail(name + " must have " + std::to_string(components) + " components");
        }
        std::vector<double> values(accessor.count * static_cast<std::size_t>(components), 0.0);
        const int size = componentSize(accessor.componentType, name);
        const std::size_t element = static_cast<std::size_t>(size * components);
        if (accessor.bufferView >= 0) {
            const auto [data, stride] = elements(accessor.bufferView, accessor.byteOffset,
                                                 accessor.count, element, true, name);
            for (std::size_t i = 0; i < accessor.count; ++i) {
                for (int c = 0; c < components; ++c) {
                    values[i * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] =
                        component(data + i * stride + static_cast<std::size_t>(c * size),
                                  accessor.componentType, accessor.normalized);
                }
            }
        }
        if (accessor.sparse.isSparse) {
            const auto& sparse = accessor.sparse;
            if (sparse.count < 0 || static_cast<std::size_t>(sparse.count) > accessor.count) {
                fail(name + ": sparse count is out of range");
            }
            if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) {
                fail(name + ": a sparse byteOffset is negative");
            }
            const auto count = static_cast<std::size_t>(sparse.count);
            const std::vector<std::uint32_t> targets = integers(
                sparse.indices.bufferView, static_cast<std::size_t>(sparse.indices.byteOffset),
                count, sparse.indices.componentType, name + " sparse indices");
            const auto [data, stride] = elements(sparse.values.bufferView,
                                                 static_cast<std::size_t>(sparse.values.byteOffset),
                                                 count, element, false, name + " sparse values");
            for (std::size_t k = 0; k < count; ++k) {
                if (targets[k] >= accessor.count) {
                    fail(name + ": sparse index " + std::to_string(targets[k]) + " is past its " +
                         std::to_string(accessor.count) + " elements");
                }
                for (int c = 0; c < components; ++c) {
                    values[targets[k] * static_cast<std::size_t>(components) +
                           static_cast<std::size_t>(c)] =
                        component(data + k * stride + static_cast<std::size_t>(c * size),
                                  accessor.componentType, accessor.normalized);
                }
            }
        }
        return values;
    }

    // An index accessor: SCALAR of unsigned byte, short or int.
    std::vector<std::uint32_t> indices(int index) const {
        const tinygltf::Accessor& accessor = checkedAccessor(index, "indices");
        const std::string name = "accessor " + std::to_string(index) + " (indices)";
        if (accessor.type != TINYGLTF_TYPE_SCALAR) fail(name + " must be SCALAR");
        if (accessor.sparse.isSparse) {
            // Rare for indices: read them as numbers, which are exact below 2^53.
            const std::vector<double> values = floats(index, 1, "indices");
            std::vector<std::uint32_t> result(values.size());
            for (std::size_t i = 0; i < values.size(); ++i)
                result[i] = static_cast<std::uint32_t>(values[i]);
            if (accessor.normalized) fail(name + " must not be normalized");
            return result;
        }
        if (accessor.bufferView < 0) return std::vector<std::uint32_t>(accessor.count, 0);
        return integers(accessor.bufferView, accessor.byteOffset, accessor.count,
                        accessor.componentType, name);
    }

    std::size_t count(int index, const std::string& what) const {
        return checkedAccessor(index, what).count;
    }

    int components(int index, const std::string& what) const {
        return componentsOf(checkedAccessor(index, what).type);
    }

private:
    const tinygltf::Accessor& checkedAccessor(int index, const std::string& what) const {
        if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) {
            fail(what + " names accessor " + std::to_string(index) + ", but the file has " +
                 std::to_string(model.accessors.size()));
        }
        const tinygltf::Accessor& accessor = model.accessors[static_cast<std::size_t>(index)];
        if (accessor.count > kMaxAccessorCount) {
            fail("accessor " + std::to_string(index) + " has more than 2^26 elements");
        }
        return accessor;
    }

    static int componentsOf(int type) {
        switch (type) {
            case TINYGLTF_TYPE_SCALAR:
                return 1;
            case TINYGLTF_TYPE_VEC2:
                return 2;
            case TINYGLTF_TYPE_VEC3:
                return 3;
            case TINYGLTF_TYPE_VEC4:
                return 4;
            default:
                return 0;
        }
    }

    int componentSize(int type, const std::string& name) const {
        switch (type) {
            case TINYGLTF_COMPONENT_TYPE_BYTE:
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                return 1;
            case TINYGLTF_COMPONENT_TYPE_SHORT:
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
                return 2;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            case TINYGLTF_COMPONENT_TYPE_FLOAT:
                return 4;
            default:
                fail(name + " has an unknown componentType " + std::to_string(type));
        }
    }

    // The start of `count` elements of `element` bytes at `offset` in a buffer view, and
    // their stride (the view's byteStride where `strided`), all inside the view and its
    // buffer.
    std::pair<const unsigned char*, std::size_t> elements(int viewIndex, std::size_t offset,
                                                          std::size_t count, std::size_t element,
                                                          bool strided,
                                                          const std::string& name) const {
        if (viewIndex < 0 || static_cast<std::size_t>(viewIndex) >= model.bufferViews.size()) {
            fail(name + " names buffer view " + std::to_string(viewIndex) + ", but the file has " +
                 std::to_string(model.bufferViews.size()));
        }
        const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(viewIndex)];
        const std::string viewName = "buffer view " + std::to_string(viewIndex);
        if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size()) {
            fail(viewName + " names buffer " + std::to_string(view.buffer) + ", but the file has " +
                 std::to_string(model.buffers.size()));
        }
        const std::size_t bufferSize =
            model.buffers[static_cast<std::size_t>(view.buffer)].data.size();
        if (view.byteOffset > bufferSize || view.byteLength > bufferSize - view.byteOffset) {
            fail(viewName + " points outside buffer " + std::to_string(view.buffer) + " (bytes " +
                 std::to_string(view.byteOffset) + " + " + std::to_string(view.byteLength) +
                 " of " + std::to_string(bufferSize) + ")");
        }
        std::size_t stride = element;
        if (strided && view.byteStride != 0) {
            if (view.byteStride < element) {
                fail(viewName + " has a byteStride of " + std::to_string(view.byteStride) +
                     ", less than the " + std::to_string(element) + " bytes of " + name);
            }
            stride = view.byteStride;
        }
        if (count > 0) {
            // count <= 2^26 and stride <= 2^32: no overflow in 64 bits.
            const std::uint64_t end =
                std::uint64_t{offset} + std::uint64_t{count - 1} * stride + element;
            if (offset > view.byteLength || end > view.byteLength) {
                fail(name + " reads past the end of " + viewName + " (" + std::to_string(end) +
                     " > " + std::to_string(view.byteLength) + " bytes)");
            }
        }
        const auto& data = model.buffers[static_cast<std::size_t>(view.buffer)].data;
        return {data.data() + view.byteOffset + offset, stride};
    }

    std::vector<std::uint32_t> integers(int viewIndex, std::size_t offset, std::size_t count,
                                        int type, const std::string& name) const {
        if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
            fail(name + " must be unsigned bytes, shorts or ints");
        }
        const auto size = static_cast<std::size_t>(componentSize(type, name));
        std::vector<std::uint32_t> result(count);
        if (count == 0) return result;
        const auto [data, stride] = elements(viewIndex, offset, count, size, true, name);
        for (std::size_t i = 0; i < count; ++i) {
            result[i] = static_cast<std::uint32_t>(component(data + i * stride, type, false));
        }
        return result;
    }

    // One component; glTF's normalized integers map to [0, 1] or [-1, 1].
    template <typename T>
    static double decode(const unsigned char* p, bool normalized) {
        T v;
        std::memcpy(&v, p, sizeof v);
        if (!normalized) return static_cast<double>(v);
        return std::max(static_cast<double>(v) / std::numeric_limits<T>::max(), -1.0);
    }

    static double component(const unsigned char* p, int type, bool normalized) {
        switch (type) {
            case TINYGLTF_COMPONENT_TYPE_BYTE:
                return decode<std::int8_t>(p, normalized);
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                return decode<std::uint8_t>(p, normalized);
            case TINYGLTF_COMPONENT_TYPE_SHORT:
                return decode<std::int16_t>(p, normalized);
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
                return decode<std::uint16_t>(p, normalized);
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
                return decode<std::uint32_t>(p, normalized);
            default:
                return decode<float>(p, false);
        }
    }

    const tinygltf::Model& model;
    const std::string& fileName;
};

// ---- Materials ----------------------------------------------------------------------------

double number(const std::vector<double>& values, std::size_t i, double fallback) {
    return i < values.size() && std::isfinite(values[i]) ? values[i] : fallback;
}

float clamp01(double value) {
    return static_cast<float>(std::clamp(value, 0.0, 1.0));
}

Material gltfMaterial(const std::vector<double>& baseColor, double metallic, double roughness,
                      const std::vector<double>& emissive, double emissiveStrength,
                      const std::string& name) {
    Material m;
    m.name = name;
    const vec3 base(clamp01(number(baseColor, 0, 1.0)), clamp01(number(baseColor, 1, 1.0)),
                    clamp01(number(baseColor, 2, 1.0)));
    const float metal = clamp01(std::isfinite(metallic) ? metallic : 1.0);
    m.diffuse = base;
    m.ambient = base;
    // README "Meshes": the Phong reading of metallic/roughness.
    m.specular = glm::mix(vec3(0.04f), base, metal);
    const double r = std::clamp(std::isfinite(roughness) ? roughness : 1.0, 0.0, 1.0);
    const double r4 = r * r * r * r;
    m.shininess =
        r4 <= 2.0 / 1002.0 ? 1000.0f : static_cast<float>(std::clamp(2.0 / r4 - 2.0, 1.0, 1000.0));
    const double strength =
        std::isfinite(emissiveStrength) && emissiveStrength >= 0.0 ? emissiveStrength : 1.0;
    m.emissive = vec3(static_cast<float>(std::max(0.0, number(emissive, 0, 0.0)) * strength),
                      static_cast<float>(std::max(0.0, number(emissive, 1, 0.0)) * strength),
                      static_cast<float>(std::max(0.0, number(emissive, 2, 0.0)) * strength));
    return m;
}

// ---- The scene graph ----------------------------------------------------------------------

class Loader {
public:
    Loader(const tinygltf::Model& model, const std::string& fileName, const Warnings& warn,
           FileGuard& guard)
        : model(model), fileName(fileName), warn(warn), guard(guard), reader(model, fileName) {}

    GltfModel load() {
        for (const auto& m : model.materials) result.mesh.materials.push_back(material(m));
        if (model.scenes.empty()) {
            // No scene: nothing is to be rendered (glTF 2.0 §3.5.1 allows it).
            return std::move(result);
        }
        int sceneIndex = model.defaultScene;
        if (sceneIndex < 0) sceneIndex = 0;
        if (static_cast<std::size_t>(sceneIndex) >= model.scenes.size()) {
            reader.fail("scene " + std::to_string(sceneIndex) + " is not in the file (it has " +
                        std::to_string(model.scenes.size()) + ")");
        }
        onPath.assign(model.nodes.size(), false);
        for (int root : model.scenes[static_cast<std::size_t>(sceneIndex)].nodes) {
            visit(root, glm::dmat4(1.0), "scene " + std::to_string(sceneIndex));
        }
        if (needsDefaultMaterial) {
            result.mesh.materials.push_back(gltfMaterial({}, 1.0, 1.0, {}, 1.0, "default"));
            const int index = static_cast<int>(result.mesh.materials.size()) - 1;
            for (Triangle& t : result.mesh.triangles) {
                if (t.material < 0) t.material = index;
            }
        }
        return std::move(result);
    }

private:
    Material material(const tinygltf::Material& m) {
        double strength = 1.0;
        const auto it = m.extensions.find("KHR_materials_emissive_strength");
        if (it != m.extensions.end() && it->second.Has("emissiveStrength") &&
            it->second.Get("emissiveStrength").IsNumber()) {
            strength = it->second.Get("emissiveStrength").GetNumberAsDouble();
        }
        const auto& pbr = m.pbrMetallicRoughness;
        Material material = gltfMaterial(pbr.baseColorFactor, pbr.metallicFactor,
                                         pbr.roughnessFactor, m.emissiveFactor, strength, m.name);
        const std::string name = "material " + quoted(m.name);
        std::tie(material.diffuseTexture, material.diffuseTexCoord) =
            texture(pbr.baseColorTexture, name + " baseColorTexture");
        std::tie(material.emissiveTexture, material.emissiveTexCoord) =
            texture(m.emissiveTexture, name + " emissiveTexture");
        if (!warnedMaps && (m.normalTexture.index >= 0 || m.occlusionTexture.index >= 0 ||
                            pbr.metallicRoughnessTexture.index >= 0)) {
            warn(fileName + ": umbra reads base colour and emissive textures only: ignoring " +
                 "normal, occlusion and metallic-roughness textures");
            warnedMaps = true;
        }
        return material;
    }

    // A material's texture: its index in result.mesh.textures (-1: none) and texture
    // coordinate set. Each image is decoded once, when a material first uses it.
    std::pair<int, int> texture(const tinygltf::TextureInfo& info, const std::string& name) {
        if (info.index < 0) return {-1, 0};
        if (static_cast<std::size_t>(info.index) >= model.textures.size()) {
            reader.fail(name + " names texture " + std::to_string(info.index) +
                        ", but the file has " + std::to_string(model.textures.size()));
        }
        if (info.texCoord < 0 || info.texCoord >= kTexCoordSets) {
            warn(fileName + ": " + name + " reads TEXCOORD_" + std::to_string(info.texCoord) +
                 "; umbra reads TEXCOORD_0 and TEXCOORD_1 only, so it is ignored");
            return {-1, 0};
        }
        if (info.extensions.count("KHR_texture_transform") && !warnedTransform) {
            warn(fileName + ": ignoring KHR_texture_transform (textures are not offset, " +
                 "rotated or scaled)");
            warnedTransform = true;
        }
        const auto key = static_cast<std::size_t>(info.index);
        if (textureSlots.empty()) textureSlots.assign(model.textures.size(), -1);
        if (textureSlots[key] < 0) {
            const tinygltf::Texture& t = model.textures[key];
            const std::string textureName = "textures[" + std::to_string(info.index) + "]";
            if (t.source < 0) {
                // Only an extension's image (KTX2, WebP) and no PNG or JPEG to fall back on.
                if (!warnedSourceless) {
                    warn(fileName + ": " + textureName + " has no PNG or JPEG source; " + name +
                         " and any other such texture are ignored");
                }
                warnedSourceless = true;
                return {-1, 0};
            }
            Texture texture;
            texture.image = image(t.source, textureName);
            if (t.sampler >= 0) {
                if (static_cast<std::size_t>(t.sampler) >= model.samplers.size()) {
                    reader.fail(textureName + " names sampler " + std::to_string(t.sampler) +
                                ", but the file has " + std::to_string(model.samplers.size()));
                }
                const tinygltf::Sampler& sampler =
                    model.samplers[static_cast<std::size_t>(t.sampler)];
                texture.wrapS = wrap(sampler.wrapS, textureName);
                texture.wrapT = wrap(sampler.wrapT, textureName);
            }
            textureSlots[key] = static_cast<int>(result.mesh.textures.size());
            result.mesh.textures.push_back(texture);
        }
        return {textureSlots[key], info.texCoord};
    }

    // The bytes of an image's file: its URI percent-decoded (RFC 3986), then read like a
    // buffer, only inside the model's folder and within the size budget.
    std::string imageFile(const std::string& uri) {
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
                reader.fail("image URI " + quoted(uri) + " has a bad percent escape");
            }
            path += static_cast<char>(high * 16 + low);
            i += 2;
        }
        std::string reason;
        if (!guard.allowed(path, reason)) {
            reader.fail("file " + quoted(displayName(path, guard)) + " " + reason);
        }
        std::string bytes =
            readWhole(fs::weakly_canonical(guard.resolve(path)), guard.budget, reason);
        if (!reason.empty()) reader.fail("file " + quoted(displayName(path, guard)) + " " + reason);
        guard.budget -= bytes.size();
        return bytes;
    }

    Wrap wrap(int mode, const std::string& name) const {
        switch (mode) {
            case TINYGLTF_TEXTURE_WRAP_REPEAT:
                return Wrap::Repeat;
            case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
                return Wrap::Clamp;
            case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
                return Wrap::Mirror;
            default:
                reader.fail(name + " has an unknown wrap mode " + std::to_string(mode));
        }
    }

    int image(int index, const std::string& textureName) {
        if (index < 0 || static_cast<std::size_t>(index) >= model.images.size()) {
            reader.fail(textureName + " names image " + std::to_string(index) +
                        ", but the file has " + std::to_string(model.images.size()));
        }
        const auto key = static_cast<std::size_t>(index);
        if (imageSlots.empty()) imageSlots.assign(model.images.size(), -1);
        if (imageSlots[key] < 0) {
            const tinygltf::Image& image = model.images[key];
            const std::string name =
                fileName + ": images[" + std::to_string(index) + "]" +
                (image.uri.empty() || image.uri.starts_with("data:") ? std::string()
                                                                     : " " + quoted(image.uri));
            std::string file;
            if (image.image.empty() && !image.uri.empty() && !image.uri.starts_with("data:")) {
                file = imageFile(image.uri);
            } else if (image.image.empty()) {
                reader.fail(name.substr(fileName.size() + 2) + " has no data");
            }
            const std::string_view bytes =
                !file.empty() ? std::string_view(file)
                              : std::string_view(reinterpret_cast<const char*>(image.image.data()),
                                                 image.image.size());
            imageSlots[key] = static_cast<int>(result.mesh.images.size());
            result.mesh.images.push_back(decodeImage(bytes, name));
            decodedTexels += result.mesh.images.back().rgba.size() / 4;
            if (decodedTexels > kMaxModelTexels) {
                reader.fail("the model's textures have more than 2^28 texels, umbra's limit");
            }
        }
        return imageSlots[key];
    }

    glm::dmat4 localMatrix(const tinygltf::Node& node, const std::string& name) const {
        const auto finite = [](const std::vector<double>& v) {
            return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
        };
        if (!finite(node.matrix) || !finite(node.translation) || !finite(node.rotation) ||
            !finite(node.scale)) {
            reader.fail(name + " has a transform that is not finite");
        }
        if (!node.matrix.empty()) {
            if (node.matrix.size() != 16) reader.fail(name + ": matrix must have 16 numbers");
            glm::dmat4 m(1.0);
            for (int c = 0; c < 4; ++c) {
                for (int r = 0; r < 4; ++r)
                    m[c][r] = node.matrix[static_cast<std::size_t>(c * 4 + r)];
            }
            return m;
        }
        glm::dmat4 t(1.0);
        if (!node.translation.empty()) {
            if (node.translation.size() != 3)
                reader.fail(name + ": translation must have 3 numbers");
            t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
        }
        glm::dmat4 r(1.0);
        if (!node.rotation.empty()) {
            if (node.rotation.size() != 4) reader.fail(name + ": rotation must have 4 numbers");
            glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
            const double length = glm::length(q);
            if (length > 0.0) q = q / length;
            r = glm::mat4_cast(q);
        }
        glm::dmat4 s(1.0);
        if (!node.scale.empty()) {
            if (node.scale.size() != 3) reader.fail(name + ": scale must have 3 numbers");
            s[0][0] = node.scale[0];
            s[1][1] = node.scale[1];
            s[2][2] = node.scale[2];
        }
        return t * r * s;
    }

    void visit(int index, const glm::dmat4& parent, const std::string& from) {
        if (index < 0 || static_cast<std::size_t>(index) >= model.nodes.size()) {
            reader.fail(from + " names node " + std::to_string(index) + ", but the file has " +
                        std::to_string(model.nodes.size()));
        }
        const auto i = static_cast<std::size_t>(index);
        const std::string name = "node " + std::to_string(index);
        if (onPath[i]) reader.fail(name + " is its own ancestor (a cycle in the node hierarchy)");
        if (++instances > kMaxNodeInstances) {
            reader.fail("the node hierarchy has more than 2^20 node instances");
        }
        const tinygltf::Node& node = model.nodes[i];
        const glm::dmat4 world = parent * localMatrix(node, name);
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 4; ++r) {
                if (!std::isfinite(world[c][r]))
                    reader.fail(name + ": its world transform is not finite");
            }
        }
        if (node.mesh >= 0) addMesh(node.mesh, world, name);
        if (node.mesh < -1 ||
            (node.mesh >= 0 && static_cast<std::size_t>(node.mesh) >= model.meshes.size()))
            reader.fail(name + " names mesh " + std::to_string(node.mesh) + ", not in the file");
        if (node.camera >= 0 && !result.camera) result.camera = camera(node.camera, world, name);
        const auto light = node.extensions.find("KHR_lights_punctual");
        if (light != node.extensions.end() && light->second.Has("light")) {
            const tinygltf::Value& value = light->second.Get("light");
            if (!value.IsNumber())
                reader.fail(name + ": KHR_lights_punctual light must be a number");
            addLight(value.GetNumberAsInt(), world, name);
        }
        onPath[i] = true;
        for (int child : node.children) visit(child, world, name);
        onPath[i] = false;
    }

    static vec3 origin(const glm::dmat4& world) { return vec3(glm::dvec3(world[3])); }
    static vec3 forward(const glm::dmat4& world) {
        const glm::dvec3 d = glm::dmat3(world) * glm::dvec3(0.0, 0.0, -1.0);
        const double length = glm::length(d);
        return length > 0.0 ? vec3(d / length) : vec3(0.0f, 0.0f, -1.0f);
    }

    Camera camera(int index, const glm::dmat4& world, const std::string& name) const {
        if (static_cast<std::size_t>(index) >= model.cameras.size()) {
            reader.fail(name + " names camera " + std::to_string(index) + ", but the file has " +
                        std::to_string(model.cameras.size()));
        }
        const tinygltf::Camera& c = model.cameras[static_cast<std::size_t>(index)];
        Camera camera;
        camera.position = origin(world);
        camera.target = camera.position + forward(world);
        const glm::dvec3 up = glm::dmat3(world) * glm::dvec3(0.0, 1.0, 0.0);
        camera.up = glm::length(up) > 0.0 ? vec3(glm::normalize(up)) : vec3(0.0f, 1.0f, 0.0f);
        double aspect = 0.0;
        const std::string cameraName = "camera " + std::to_string(index);
        if (c.type == "orthographic") {
            const double ymag = std::fabs(c.orthographic.ymag);
            if (!(ymag > 0.0) || !std::isfinite(ymag))
                reader.fail(cameraName + ": ymag must not be 0");
            camera.projection = Projection::Orthographic;
            camera.orthoHeight = static_cast<float>(2.0 * ymag);
            const double xmag = std::fabs(c.orthographic.xmag);
            if (xmag > 0.0 && std::isfinite(xmag)) aspect = xmag / ymag;
        } else {
            const double yfov = c.perspective.yfov;
            if (!(yfov > 0.0 && yfov < std::acos(-1.0))) {
                reader.fail(cameraName + ": yfov must be between 0 and pi");
            }
            camera.fov = static_cast<float>(yfov * 180.0 / std::acos(-1.0));
            if (c.perspective.aspectRatio > 0.0 && std::isfinite(c.perspective.aspectRatio))
                aspect = c.perspective.aspectRatio;
        }
        camera.width = 640;
        if (aspect > 0.0) {
            camera.height = static_cast<int>(
                std::clamp(std::round(640.0 / aspect), 1.0, static_cast<double>(kMaxImageSize)));
        } else {
            camera.height = 480;
        }
        return camera;
    }

    void addLight(int index, const glm::dmat4& world, const std::string& name) {
        if (index < 0 || static_cast<std::size_t>(index) >= model.lights.size()) {
            reader.fail(name + " names light " + std::to_string(index) + ", but the file has " +
                        std::to_string(model.lights.size()));
        }
        const tinygltf::Light& l = model.lights[static_cast<std::size_t>(index)];
        const std::string lightName = "light " + std::to_string(index);
        Light light;
        if (l.type == "point") {
            light.type = LightType::Point;
        } else if (l.type == "spot") {
            light.type = LightType::Spot;
        } else if (l.type == "directional") {
            light.type = LightType::Directional;
        } else {
            reader.fail(lightName + " has an unknown type " + quoted(l.type));
        }
        const double intensity = std::isfinite(l.intensity) ? std::max(0.0, l.intensity) : 1.0;
        const vec3 colour(static_cast<float>(std::max(0.0, number(l.color, 0, 1.0)) * intensity),
                          static_cast<float>(std::max(0.0, number(l.color, 1, 1.0)) * intensity),
                          static_cast<float>(std::max(0.0, number(l.color, 2, 1.0)) * intensity));
        light.diffuse = colour;
        light.specular = colour;
        light.position = origin(world);
        light.direction = forward(world);
        if (light.type != LightType::Directional) {
            light.attenuation = {0.0f, 0.0f, 1.0f};  // shading.md §3
            if (l.range > 0.0 && std::isfinite(l.range)) light.range = static_cast<float>(l.range);
        }
        if (light.type == LightType::Spot) {
            const double kHalfPi = std::acos(-1.0) / 2.0;
            const double inner = l.spot.innerConeAngle;
            const double outer = l.spot.outerConeAngle;
            if (!(inner >= 0.0 && inner < outer && outer <= kHalfPi)) {
                reader.fail(lightName +
                            ": spot cone angles must satisfy 0 <= inner < outer <= pi/2");
            }
            light.innerAngle = static_cast<float>(inner * 180.0 / std::acos(-1.0));
            light.outerAngle = static_cast<float>(outer * 180.0 / std::acos(-1.0));
        }
        result.lights.push_back(light);
    }

    void addMesh(int index, const glm::dmat4& world, const std::string& name) {
        if (static_cast<std::size_t>(index) >= model.meshes.size()) {
            reader.fail(name + " names mesh " + std::to_string(index) + ", but the file has " +
                        std::to_string(model.meshes.size()));
        }
        const std::string meshName = "mesh " + std::to_string(index);
        Mesh part;
        const auto& primitives = model.meshes[static_cast<std::size_t>(index)].primitives;
        for (std::size_t p = 0; p < primitives.size(); ++p) {
            addPrimitive(primitives[p], part, meshName + " primitive " + std::to_string(p));
        }
        if (glm::determinant(glm::dmat3(world)) == 0.0) return;  // scaled to nothing: unseen
        if (!transformMesh(part, world)) {
            reader.fail(name + " moves a vertex of " + meshName + " out of float range");
        }
        if (result.mesh.triangles.size() + part.triangles.size() > kMaxObjTriangles) {
            reader.fail("the model has more than 2^26 triangles");
        }
        result.mesh.triangles.insert(result.mesh.triangles.end(), part.triangles.begin(),
                                     part.triangles.end());
    }

    void addPrimitive(const tinygltf::Primitive& primitive, Mesh& part, const std::string& name) {
        int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            mode != TINYGLTF_MODE_TRIANGLE_FAN) {
            if (mode < 0 || mode > 6)
                reader.fail(name + " has an unknown mode " + std::to_string(mode));
            if (!warnedModes) {
                warn(fileName +
                     ": skipping point and line primitives (only triangles are rendered)");
            }
            warnedModes = true;
            return;
        }
        int material = -1;
        if (primitive.material >= 0) {
            if (static_cast<std::size_t>(primitive.material) >= model.materials.size()) {
                reader.fail(name + " names material " + std::to_string(primitive.material) +
                            ", but the file has " + std::to_string(model.materials.size()));
            }
            material = primitive.material;
        } else {
            needsDefaultMaterial = true;
        }
        const auto position = primitive.attributes.find("POSITION");
        if (position == primitive.attributes.end()) return;  // glTF: then it is not rendered
        const std::vector<double> positions = reader.floats(position->second, 3, "POSITION");
        const std::size_t vertices = positions.size() / 3;
        for (double v : positions) {
            if (!std::isfinite(v)) reader.fail(name + ": a POSITION is not a finite number");
        }
        std::vector<double> normals;
        const auto normal = primitive.attributes.find("NORMAL");
        if (normal != primitive.attributes.end()) {
            normals = reader.floats(normal->second, 3, "NORMAL");
            if (normals.size() != positions.size()) {
                reader.fail(name + ": NORMAL and POSITION have different counts");
            }
        }
        // TEXCOORD_0 and _1 (float, or normalized unsigned byte/short) and COLOR_0 (RGB or
        // RGBA; alpha is not used), one element per vertex like NORMAL.
        const auto perVertex = [&](const std::string& attribute, int components) {
            const auto found = primitive.attributes.find(attribute);
            if (found == primitive.attributes.end()) return std::vector<double>();
            std::vector<double> values = reader.floats(found->second, components, attribute);
            if (values.size() != vertices * static_cast<std::size_t>(components)) {
                reader.fail(name + ": " + attribute + " and POSITION have different counts");
            }
            for (double v : values) {
                if (!std::isfinite(v) || std::fabs(v) > 1e30) {
                    reader.fail(name + ": a " + attribute + " value is not a finite number");
                }
            }
            return values;
        };
        std::vector<double> texcoords[kTexCoordSets];
        for (int set = 0; set < kTexCoordSets; ++set) {
            texcoords[set] = perVertex("TEXCOORD_" + std::to_string(set), 2);
        }
        int colorComponents = 0;
        if (const auto color = primitive.attributes.find("COLOR_0");
            color != primitive.attributes.end()) {
            colorComponents = reader.components(color->second, "COLOR_0");
            if (colorComponents != 3 && colorComponents != 4)
                reader.fail(name + ": COLOR_0 must be VEC3 or VEC4");
            // glTF 2.0 §3.7.2.1: float, or normalized unsigned byte or short.
            const tinygltf::Accessor& accessor =
                model.accessors[static_cast<std::size_t>(color->second)];
            const bool normalizedInteger =
                accessor.normalized &&
                (accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                 accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
            if (accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !normalizedInteger) {
                reader.fail(name + ": COLOR_0 must be float or normalized unsigned byte or short");
            }
        }
        const std::vector<double> colors =
            colorComponents ? perVertex("COLOR_0", colorComponents) : std::vector<double>();
        if (!warnedColorSets && primitive.attributes.count("COLOR_1")) {
            warn(fileName + ": umbra uses COLOR_0 only; ignoring COLOR_1 and above");
            warnedColorSets = true;
        }
        std::vector<std::uint32_t> order;
        if (primitive.indices >= 0) {
            order = reader.indices(primitive.indices);
            for (std::uint32_t i : order) {
                if (i >= vertices) {
                    reader.fail(name + ": index " + std::to_string(i) + " is past its " +
                                std::to_string(vertices) + " vertices");
                }
            }
        } else {
            order.resize(vertices);
            for (std::size_t i = 0; i < vertices; ++i) order[i] = static_cast<std::uint32_t>(i);
        }
        const auto corner = [&](std::uint32_t i) {
            return vec3(static_cast<float>(positions[3 * i]),
                        static_cast<float>(positions[3 * i + 1]),
                        static_cast<float>(positions[3 * i + 2]));
        };
        const auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
            const std::uint32_t ids[3] = {a, b, c};
            Triangle t;
            t.vertices[0] = corner(a);
            t.vertices[1] = corner(b);
            t.vertices[2] = corner(c);
            t.material = material;
            if (!normals.empty()) {
                std::array<vec3, 3> n;
                bool usable = true;
                for (int k = 0; k < 3; ++k) {
                    const glm::dvec3 v(normals[3 * ids[k]], normals[3 * ids[k] + 1],
                                       normals[3 * ids[k] + 2]);
                    const double length = glm::length(v);
                    if (!(length > 0.0) || !std::isfinite(length))
                        usable = false;
                    else
                        n[static_cast<std::size_t>(k)] = vec3(v / length);
                }
                if (usable) t.normals = n;
            }
            for (int set = 0; set < kTexCoordSets; ++set) {
                if (texcoords[set].empty()) continue;
                std::array<glm::vec2, 3> uv;
                for (int k = 0; k < 3; ++k) {
                    uv[static_cast<std::size_t>(k)] =
                        glm::vec2(static_cast<float>(texcoords[set][2 * ids[k]]),
                                  static_cast<float>(texcoords[set][2 * ids[k] + 1]));
                }
                t.texcoords[set] = uv;
            }
            if (!colors.empty()) {
                const auto stride = static_cast<std::size_t>(colorComponents);
                std::array<vec3, 3> rgb;
                for (int k = 0; k < 3; ++k) {
                    const std::size_t at = stride * ids[k];
                    // Colours are in [0, 1]; a float outside it is clamped.
                    rgb[static_cast<std::size_t>(k)] =
                        vec3(clamp01(colors[at]), clamp01(colors[at + 1]), clamp01(colors[at + 2]));
                }
                t.colors = rgb;
            }
            part.triangles.push_back(t);
        };
        const std::size_t n = order.size();
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            for (std::size_t i = 0; i + 2 < n; i += 3) emit(order[i], order[i + 1], order[i + 2]);
        } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            // glTF 2.0 §3.7.2.1: odd triangles swap their last two corners.
            for (std::size_t i = 0; i + 2 < n; ++i) {
                if (i % 2 == 0)
                    emit(order[i], order[i + 1], order[i + 2]);
                else
                    emit(order[i], order[i + 2], order[i + 1]);
            }
        } else {
            for (std::size_t i = 1; i + 1 < n; ++i) emit(order[i], order[i + 1], order[0]);
        }
        if (part.triangles.size() > kMaxObjTriangles)
            reader.fail("the model has more than 2^26 triangles");
    }

    const tinygltf::Model& model;
    const std::string& fileName;
    const Warnings& warn;
    FileGuard& guard;
    Reader reader;
    GltfModel result;
    std::vector<bool> onPath;
    std::size_t instances = 0;
    bool needsDefaultMaterial = false;
    bool warnedModes = false;
    bool warnedMaps = false;
    bool warnedTransform = false;
    bool warnedColorSets = false;
    bool warnedSourceless = false;
    std::uint64_t decodedTexels = 0;
    std::vector<int> textureSlots;  // model.textures -> result.mesh.textures, -1: not yet
    std::vector<int> imageSlots;    // model.images -> result.mesh.images
};

}  // namespace

GltfModel loadGltf(const std::filesystem::path& file, const Warnings& warn) {
    const std::string fileName = file.string();
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const bool binary = extension == ".glb";

    std::string reason;
    const std::string bytes = readWhole(file, kMaxModelBytes, reason);
    if (!reason.empty()) throw InputError(oneLine(fileName + ": cannot read: " + reason));

    FileGuard guard;
    std::error_code error;
    guard.folder = fs::weakly_canonical(fs::absolute(file, error).parent_path(), error);
    guard.budget = kMaxModelBytes - bytes.size();

    tinygltf::Model model;
    try {
        precheck(jsonText(bytes, binary), fileName);
        tinygltf::TinyGLTF gltf;
        gltf.SetImageLoader(keepEncodedImage, nullptr);
        gltf.SetFsCallbacks(tinygltf::FsCallbacks{guardFileExists, guardExpandPath, guardReadFile,
                                                  refuseWrite, &guard});
        std::string err;
        std::string warnings;
        const std::string baseDir = guard.folder.string();
        const bool ok =
            binary ? gltf.LoadBinaryFromMemory(&model, &err, &warnings,
                                               reinterpret_cast<const unsigned char*>(bytes.data()),
                                               static_cast<unsigned int>(bytes.size()), baseDir)
                   : gltf.LoadASCIIFromString(&model, &err, &warnings, bytes.data(),
                                              static_cast<unsigned int>(bytes.size()), baseDir);
        if (!ok) {
            throw InputError(oneLine(fileName + ": " +
                                     (!guard.refusal.empty() ? guard.refusal
                                      : err.empty()          ? std::string("not a valid glTF file")
                                                             : err)));
        }
    } catch (const InputError&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw InputError(fileName + ": not enough memory to read the model");
    } catch (const std::exception& e) {
        throw InputError(oneLine(fileName + ": not a valid glTF file: " + e.what()));
    }
    for (const std::string& name : model.extensionsRequired) {
        if (!kImplementedExtensions.count(name)) {
            throw InputError(oneLine(fileName + ": requires the glTF extension " + quoted(name) +
                                     ", which umbra does not implement"));
        }
    }
    return Loader(model, fileName, warn, guard).load();
}

Scene gltfScene(const GltfModel& model, const std::string& fileName) {
    Scene scene;
    addMesh(scene, model.mesh);
    frameModel(scene, fileName);
    if (model.camera) scene.camera = *model.camera;
    if (!model.lights.empty()) scene.lights = model.lights;
    return scene;
}

}  // namespace umbra
