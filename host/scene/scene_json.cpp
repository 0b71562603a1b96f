// The JSON scene format of scene-format.md, read strictly: every value is checked where it
// is read, by a Node that knows its JSON path, so that each error is one line naming the
// file, the path and what is wrong.
#include "scene/scene_json.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "scene/gltf.h"
#include "scene/mesh.h"
#include "scene/obj.h"
#include "scene/scene_files.h"

namespace umbra {
namespace {

using nlohmann::json;
using Keys = std::span<const std::string_view>;
using MaterialIndex = std::map<std::string, int, std::less<>>;

// ---- JSON paths: objects[3].radius, materials.red.shininess, camera.position[1] -----------

bool isPlainKey(std::string_view key) {
    const auto plain = [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '_' || c == '-';
    };
    return !key.empty() && std::all_of(key.begin(), key.end(), plain);
}

// A key that would make the path ambiguous ("a.b", "", a space) is written ["a.b"].
std::string keyPath(const std::string& parent, std::string_view key) {
    if (!isPlainKey(key)) return parent + "[" + quotedText(key) + "]";
    return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string indexPath(const std::string& parent, std::size_t index) {
    return parent + "[" + std::to_string(index) + "]";
}

// ---- Parsing the text ---------------------------------------------------------------------

std::string lineAndColumn(std::string_view text, std::size_t position) {
    const std::string_view before = text.substr(0, std::min(position, text.size()));
    const std::size_t lineStart = before.rfind('\n') + 1;  // npos + 1 == 0: the first line
    const auto line = std::count(before.begin(), before.end(), '\n') + 1;
    return "line " + std::to_string(line) + ", column " + std::to_string(before.size() - lineStart);
}

// Builds the tree as json::parse does, but refuses duplicate keys, which json::parse would
// resolve silently to the last one (a scene with two "radius" is a mistake, not a choice).
// The method names are nlohmann's SAX interface.
class TreeBuilder final : public nlohmann::json_sax<json> {
public:
    TreeBuilder(std::string_view text, const std::string& fileName)
        : text(text), fileName(fileName) {}

    json takeRoot() { return std::move(root); }

    bool null() override { return add(nullptr); }
    bool boolean(bool value) override { return add(value); }
    bool number_integer(number_integer_t value) override { return add(value); }
    bool number_unsigned(number_unsigned_t value) override { return add(value); }
    bool number_float(number_float_t value, const string_t&) override { return add(value); }
    bool string(string_t& value) override { return add(std::move(value)); }
    bool binary(binary_t& value) override { return add(json(std::move(value))); }

    bool start_object(std::size_t) override {
        open.push_back({&insert(json::object()), {}});
        return true;
    }
    bool key(string_t& key) override {
        if (open.back().value->contains(key)) {
            failInput(fileName, keyPath(openPath(), key) + ": duplicate key");
        }
        open.back().key = key;
        return true;
    }
    bool end_object() override {
        open.pop_back();
        return true;
    }
    bool start_array(std::size_t) override {
        open.push_back({&insert(json::array()), {}});
        return true;
    }
    bool end_array() override {
        open.pop_back();
        return true;
    }

    bool parse_error(std::size_t position, const std::string&,
                     const json::exception& error) override {
        constexpr std::size_t kMaxReason = 200;
        // Drop nlohmann's "[json.exception.parse_error.101] ": the message is for people.
        std::string reason = error.what();
        if (const auto end = reason.find("] "); reason.starts_with("[json.") && end != npos) {
            reason.erase(0, end + 2);
        }
        // Syntax errors name their line and column; a number overflow (1e400) does not.
        if (dynamic_cast<const json::parse_error*>(&error) == nullptr) {
            reason += " at " + lineAndColumn(text, position);
        }
        // The reason quotes the text read last, which may be long or not UTF-8.
        for (char& c : reason) {
            if (static_cast<unsigned char>(c) >= 0x80) c = '?';
        }
        if (reason.size() > kMaxReason) reason = reason.substr(0, kMaxReason) + "...";
        failInput(fileName, "not valid JSON: " + reason);
    }

private:
    static constexpr auto npos = std::string::npos;

    // An object or array not closed yet, and the key being read in an object.
    struct Open {
        json* value;
        std::string key;
    };

    json& insert(json value) {
        if (open.empty()) {
            root = std::move(value);
            return root;
        }
        // Only the innermost open container grows, so the pointers in `open` stay valid.
        Open& parent = open.back();
        // README "Limits": refused while the text is read, before a file of 10^7 "{}" has
        // cost a gigabyte of tree.
        if (open.size() == 2 && open[0].key == "lights" && parent.value->is_array() &&
            parent.value->size() == kMaxLights) {
            failInput(fileName, std::string("lights: ") + kTooManyLights);
        }
        if (parent.value->is_array()) {
            parent.value->push_back(std::move(value));
            return parent.value->back();
        }
        json& slot = (*parent.value)[parent.key];
        slot = std::move(value);
        return slot;
    }

    bool add(json value) {
        insert(std::move(value));
        return true;
    }

    // The path of the innermost open container.
    std::string openPath() const {
        std::string path;
        for (std::size_t i = 0; i + 1 < open.size(); ++i) {
            const json& container = *open[i].value;
            path = container.is_array() ? indexPath(path, container.size() - 1)
                                        : keyPath(path, open[i].key);
        }
        return path;
    }

    std::string_view text;
    const std::string& fileName;
    json root;
    std::vector<Open> open;
};

json parseTree(std::string_view text, const std::string& fileName) {
    // The parser's "unexpected end of input" at line 1, column 1 would not say what happened.
    if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
        failInput(fileName, "not valid JSON: the text is empty");
    }
    TreeBuilder builder(text, fileName);
    // parse_error() throws, so false is not expected; it is still an error, not a scene.
    if (!json::sax_parse(text.begin(), text.end(), &builder)) failInput(fileName, "not valid JSON");
    return builder.takeRoot();
}

// ---- Reading values -----------------------------------------------------------------------

// The shortest text that reads back as `value` (0.6f: "0.6", -20: "-20"), for messages.
std::string numberText(float value) {
    char text[32];
    const auto [end, error] = std::to_chars(text, text + sizeof text, value);
    return error == std::errc() ? std::string(text, end) : std::string("?");
}

// Downstream code normalizes directions in float: refuse what that would make 0, inf or NaN.
bool normalizable(vec3 v) {
    const float lengthSquared = glm::dot(v, v);
    return lengthSquared > 0.0f && lengthSquared <= std::numeric_limits<float>::max();
}

template <typename E>
struct Named {
    std::string_view name;
    E value;
};

// A value in the tree and the JSON path that leads to it. Each reader checks the type and
// the range that scene-format.md gives, and fails naming the path.
class Node {
public:
    Node(const json& value, std::string path, const std::string& fileName)
        : data(&value), path(std::move(path)), fileName(&fileName) {}

    const json& value() const { return *data; }

    [[noreturn]] void fail(std::string_view what) const {
        failInput(*fileName, (path.empty() ? "(root)" : path) + ": " + std::string(what));
    }
    // For a field that is absent, or whose error is about its absence (camera.up).
    [[noreturn]] void failAt(std::string_view key, std::string_view what) const {
        failInput(*fileName, keyPath(path, key) + ": " + std::string(what));
    }

    Node child(std::string_view key, const json& value) const {
        return {value, keyPath(path, key), *fileName};
    }
    Node element(std::size_t index) const {
        return {data->at(index), indexPath(path, index), *fileName};
    }

    std::size_t arraySize() const {
        if (!data->is_array()) fail("must be an array");
        return data->size();
    }
    void requireArray(std::size_t size, std::string_view of) const {
        if (!data->is_array() || data->size() != size) {
            fail("must be an array of " + std::to_string(size) + " " + std::string(of));
        }
    }

    // scene-format.md: every number must be usable, so also within float range (1e39 is not).
    float number() const {
        if (!data->is_number()) fail("must be a number");
        const double number = data->get<double>();
        if (!(std::fabs(number) <= std::numeric_limits<float>::max())) {
            fail("is out of float range (magnitude above 3.4e38)");
        }
        return static_cast<float>(number);
    }
    float positive() const {
        const float number = this->number();
        if (!(number > 0.0f)) fail("must be > 0");
        return number;
    }
    float nonNegative() const {
        const float number = this->number();
        if (number < 0.0f) fail("must be >= 0");
        return number;
    }
    // A number in the closed range [min, max].
    float inRange(float min, float max) const {
        const float number = this->number();
        if (!(number >= min && number <= max)) {
            fail("must be in [" + numberText(min) + ", " + numberText(max) + "]");
        }
        return number;
    }

    // An integral number (800 or 800.0), checked before conversion so 1e30 cannot overflow.
    int integer(int min, int max) const {
        if (!data->is_number()) fail("must be an integer");
        const double number = data->get<double>();
        if (std::trunc(number) != number) fail("must be an integer");
        if (number < min || number > max) {
            fail("must be in " + std::to_string(min) + ".." + std::to_string(max));
        }
        return static_cast<int>(number);
    }

    std::string text() const {
        if (!data->is_string()) fail("must be a string");
        return data->get<std::string>();
    }

    // A JSON true or false; 0, 1 and "true" are not booleans.
    bool boolean() const {
        if (!data->is_boolean()) fail("must be true or false");
        return data->get<bool>();
    }

    template <typename E, std::size_t N>
    E oneOf(const Named<E> (&names)[N]) const {
        const std::string given = text();
        std::string expected;
        for (std::size_t i = 0; i < N; ++i) {
            if (names[i].name == given) return names[i].value;
            expected += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + quotedText(names[i].name);
        }
        fail("must be " + expected + ", not " + quotedText(given));
    }

    // Vectors are arrays of 3 numbers (scene-format.md).
    vec3 vector() const {
        requireArray(3, "numbers");
        return {element(0).number(), element(1).number(), element(2).number()};
    }
    // Colours may exceed 1 (a bright light) but are never negative.
    vec3 colour() const {
        requireArray(3, "numbers");
        return {element(0).nonNegative(), element(1).nonNegative(), element(2).nonNegative()};
    }
    // A fraction of light per channel (reflective, transmissive): each in [0, 1].
    vec3 unitColour() const {
        requireArray(3, "numbers");
        return {element(0).inRange(0.0f, 1.0f), element(1).inRange(0.0f, 1.0f),
                element(2).inRange(0.0f, 1.0f)};
    }
    // Directions need not be unit length, but must have one.
    vec3 direction() const {
        const vec3 v = vector();
        if (v == vec3(0.0f)) fail("must not be zero");
        if (!normalizable(v)) fail("is too short or too long to normalize in float");
        return v;
    }

private:
    const json* data;
    std::string path;
    const std::string* fileName;
};

// A JSON object whose keys are checked against scene-format.md's list: a key that is not
// listed is an error (a misspelt key must not be silently ignored), except "extras".
class Object {
public:
    explicit Object(Node node) : node(std::move(node)) {
        if (!this->node.value().is_object()) this->node.fail("must be an object");
    }

    const Node& self() const { return node; }
    const json::object_t& members() const { return node.value().get_ref<const json::object_t&>(); }

    // Every key must be one of `keys`.
    void allowOnly(Keys keys) const { check(keys, "unknown key"); }
    // After allowOnly(every key of the kind): the keys of `owner`, one type of the kind;
    // the others belong to another type (`radius` on a plane) and are errors too.
    void allowOnly(Keys keys, std::string_view owner) const {
        check(keys, "not a field of " + std::string(owner));
    }

    std::optional<Node> get(std::string_view key) const {
        const auto member = members().find(key);
        if (member == members().end()) return std::nullopt;
        return node.child(key, member->second);
    }
    Node need(std::string_view key) const {
        if (auto value = get(key)) return *value;
        node.failAt(key, "missing required field");
    }

private:
    void check(Keys keys, const std::string& what) const {
        for (const auto& [key, value] : members()) {
            if (key != "extras" && std::find(keys.begin(), keys.end(), key) == keys.end()) {
                node.failAt(key, what);
            }
        }
    }

    Node node;
};

// ---- The scene, field by field as scene-format.md lists them --------------------------------

constexpr std::string_view kRootKeys[] = {"camera",     "background", "ambient",  "samples",
                                          "shadowBias", "output",     "maxDepth", "materials",
                                          "lights",     "objects"};
constexpr std::string_view kCameraKeys[] = {"position",   "target", "up",     "fov",
                                            "projection", "width",  "height", "orthoHeight"};
// orthoHeight is the orthographic camera's only (scene-format.md: required for it).
constexpr std::string_view kPerspectiveCameraKeys[] = {"position",   "target", "up",    "fov",
                                                       "projection", "width",  "height"};
constexpr std::string_view kOutputKeys[] = {"encoding", "exposure", "toneMap"};
constexpr std::string_view kMaterialKeys[] = {
    "diffuse",    "ambient",      "specular",    "shininess", "emissive", "model",
    "reflective", "transmissive", "ior",         "thin",      "fresnel",  "alphaMode",
    "alpha",      "alphaCutoff",  "doubleSided", "unlit"};
constexpr std::string_view kLightKeys[] = {"type",    "position",   "direction",
                                           "diffuse", "specular",   "attenuation",
                                           "range",   "innerAngle", "outerAngle"};
constexpr std::string_view kPointLightKeys[] = {"type",     "position",    "diffuse",
                                                "specular", "attenuation", "range"};
// attenuation and range act on point and spot lights only (shading.md §3: att_i).
constexpr std::string_view kDirectionalLightKeys[] = {"type", "direction", "diffuse", "specular"};
constexpr std::string_view kObjectKeys[] = {"type",   "material", "center",  "radius", "point",
                                            "normal", "vertices", "normals", "file",   "transform"};
constexpr std::string_view kSphereKeys[] = {"type", "material", "center", "radius"};
constexpr std::string_view kPlaneKeys[] = {"type", "material", "point", "normal"};
constexpr std::string_view kTriangleKeys[] = {"type", "material", "vertices", "normals"};
constexpr std::string_view kMeshKeys[] = {"type", "file", "transform", "material"};
constexpr std::string_view kTransformKeys[] = {"translate", "rotate", "scale"};

enum class ObjectType { Sphere, Plane, Triangle, Mesh };

constexpr Named<Projection> kProjections[] = {{"perspective", Projection::Perspective},
                                              {"orthographic", Projection::Orthographic}};
constexpr Named<Encoding> kEncodings[] = {{"linear", Encoding::Linear}, {"srgb", Encoding::Srgb}};
constexpr Named<ToneMap> kToneMaps[] = {{"clamp", ToneMap::Clamp},
                                        {"none", ToneMap::None},
                                        {"reinhard", ToneMap::Reinhard},
                                        {"aces", ToneMap::Aces},
                                        {"pbrNeutral", ToneMap::PbrNeutral}};
constexpr Named<ShadingModel> kShadingModels[] = {{"phong", ShadingModel::Phong},
                                                  {"blinn", ShadingModel::Blinn}};
constexpr Named<AlphaMode> kAlphaModes[] = {
    {"opaque", AlphaMode::Opaque}, {"mask", AlphaMode::Mask}, {"blend", AlphaMode::Blend}};
constexpr Named<LightType> kLightTypes[] = {{"point", LightType::Point},
                                            {"spot", LightType::Spot},
                                            {"directional", LightType::Directional}};
constexpr Named<ObjectType> kObjectTypes[] = {{"sphere", ObjectType::Sphere},
                                              {"plane", ObjectType::Plane},
                                              {"triangle", ObjectType::Triangle},
                                              {"mesh", ObjectType::Mesh}};

// Exactly parallel: in double the products of floats are exact, so the cross product is
// zero only when they are.
bool parallel(vec3 a, vec3 b) {
    const glm::dvec3 side = glm::cross(glm::dvec3(a), glm::dvec3(b));
    return side == glm::dvec3(0.0);
}

Camera readCamera(const Object& camera) {
    camera.allowOnly(kCameraKeys);
    Camera c;
    if (auto v = camera.get("projection")) c.projection = v->oneOf(kProjections);
    const bool orthographic = c.projection == Projection::Orthographic;
    if (!orthographic) camera.allowOnly(kPerspectiveCameraKeys, "a perspective camera");

    c.position = camera.need("position").vector();
    c.target = camera.need("target").vector();
    if (auto v = camera.get("up")) c.up = v->direction();
    if (auto v = camera.get("fov")) {
        c.fov = v->number();
        if (!(c.fov > 0.0f && c.fov < 180.0f)) v->fail("must be > 0 and < 180 (degrees)");
    }
    if (orthographic) c.orthoHeight = camera.need("orthoHeight").positive();
    if (auto v = camera.get("width")) c.width = v->integer(1, kMaxImageSize);
    if (auto v = camera.get("height")) c.height = v->integer(1, kMaxImageSize);

    // scene-format.md: up must not be parallel to target - position; nor may the camera
    // basis, built in float from their cross product, degenerate.
    const vec3 view = c.target - c.position;
    if (view == vec3(0.0f)) camera.self().failAt("target", "must differ from camera.position");
    if (!normalizable(view)) {
        camera.self().failAt("target", "target - position is too short or too long to normalize");
    }
    if (parallel(c.up, view) ||
        !normalizable(glm::cross(glm::normalize(c.up), glm::normalize(view)))) {
        camera.self().failAt("up", camera.get("up") ? "must not be parallel to target - position"
                                                    : "the default [0, 1, 0] is parallel to "
                                                      "target - position: give an up");
    }
    return c;
}

void readOutput(const Object& output, Scene& scene) {
    output.allowOnly(kOutputKeys);
    if (auto v = output.get("encoding")) scene.encoding = v->oneOf(kEncodings);
    if (auto v = output.get("exposure")) scene.exposure = v->inRange(-kMaxExposure, kMaxExposure);
    if (auto v = output.get("toneMap")) scene.toneMap = v->oneOf(kToneMaps);
}

int readSamples(const Node& node) {
    const int samples = node.integer(1, kMaxSamples);
    if (samplesPerAxis(samples) == 0) node.fail("must be a perfect square (1, 4, 9, 16 ...)");
    return samples;
}

// scene-format.md: reflective + transmissive <= 1 in every channel (a surface gives back no
// more light than it gets). Compared in float, as the backends add them: decimals that sum
// to exactly 1 stay at 1 after rounding.
void checkEnergy(const Object& m, vec3 reflective, vec3 transmissive) {
    constexpr std::string_view kChannels[] = {"red", "green", "blue"};
    for (int c = 0; c < 3; ++c) {
        if (reflective[c] + transmissive[c] > 1.0f) {
            m.self().fail("reflective + transmissive must be <= 1 in every channel, but " +
                          std::string(kChannels[c]) + " is " + numberText(reflective[c]) + " + " +
                          numberText(transmissive[c]));
        }
    }
}

Material readMaterial(const Object& m, const std::string& name) {
    m.allowOnly(kMaterialKeys);
    Material material;
    material.name = name;
    if (auto v = m.get("diffuse")) material.diffuse = v->colour();
    material.ambient = material.diffuse;  // scene-format.md: ambient defaults to its diffuse
    if (auto v = m.get("ambient")) material.ambient = v->colour();
    if (auto v = m.get("specular")) material.specular = v->colour();
    if (auto v = m.get("shininess")) material.shininess = v->nonNegative();
    if (auto v = m.get("emissive")) material.emissive = v->colour();
    if (auto v = m.get("model")) material.model = v->oneOf(kShadingModels);
    // shading.md §7: written even as [0, 0, 0], reflective is "given" (F0 under fresnel).
    if (auto v = m.get("reflective")) material.reflective = v->unitColour();
    if (auto v = m.get("transmissive")) material.transmissive = v->unitColour();
    checkEnergy(m, material.reflective.value_or(vec3(0.0f)), material.transmissive);
    if (auto v = m.get("ior")) material.ior = v->positive();
    if (auto v = m.get("thin")) material.thin = v->boolean();
    if (auto v = m.get("fresnel")) material.fresnel = v->boolean();
    // shading.md §2a: alpha and alphaCutoff may be given whatever the mode ("opaque: α = 1,
    // whatever the values").
    if (auto v = m.get("alphaMode")) material.alphaMode = v->oneOf(kAlphaModes);
    if (auto v = m.get("alpha")) material.alpha = v->inRange(0.0f, 1.0f);
    if (auto v = m.get("alphaCutoff")) material.alphaCutoff = v->inRange(0.0f, 1.0f);
    if (auto v = m.get("doubleSided")) material.doubleSided = v->boolean();
    if (auto v = m.get("unlit")) material.unlit = v->boolean();
    return material;
}

// Scene::materials in the order of their names (the JSON object's order is not kept).
void readMaterials(const Object& materials, Scene& scene, MaterialIndex& index) {
    for (const auto& [name, value] : materials.members()) {
        if (name == "extras") continue;  // free here as in every object
        index.emplace(name, static_cast<int>(scene.materials.size()));
        scene.materials.push_back(readMaterial(Object(materials.self().child(name, value)), name));
    }
}

// [kc, kl, kq]: kc + kl*d + kq*d*d must stay > 0 for every d >= 0 (scene-format.md), which
// holds exactly when none is negative and not all are zero.
vec3 readAttenuation(const Node& node) {
    const vec3 k = node.colour();
    if (k == vec3(0.0f)) node.fail("must not be all zero (kc + kl*d + kq*d*d must stay > 0)");
    return k;
}

Light readLight(const Object& l) {
    l.allowOnly(kLightKeys);
    Light light;
    light.type = l.need("type").oneOf(kLightTypes);
    // A spot light has every key of kLightKeys; the others have fewer.
    if (light.type == LightType::Point) l.allowOnly(kPointLightKeys, "a point light");
    if (light.type == LightType::Directional) {
        l.allowOnly(kDirectionalLightKeys, "a directional light");
    }

    if (light.type != LightType::Directional) light.position = l.need("position").vector();
    if (light.type != LightType::Point) light.direction = l.need("direction").direction();
    if (auto v = l.get("diffuse")) light.diffuse = v->colour();
    if (auto v = l.get("specular")) light.specular = v->colour();
    if (auto v = l.get("attenuation")) light.attenuation = readAttenuation(*v);
    if (auto v = l.get("range")) light.range = v->positive();

    if (light.type == LightType::Spot) {
        // scene-format.md: cone half-angles, 0 <= inner <= outer <= 90.
        const Node inner = l.need("innerAngle");
        const Node outer = l.need("outerAngle");
        light.innerAngle = inner.number();
        light.outerAngle = outer.number();
        if (!(light.innerAngle >= 0.0f && light.innerAngle <= 90.0f)) {
            inner.fail("must be in 0..90 (degrees)");
        }
        if (!(light.outerAngle >= 0.0f && light.outerAngle <= 90.0f)) {
            outer.fail("must be in 0..90 (degrees)");
        }
        if (light.innerAngle > light.outerAngle) inner.fail("must be <= outerAngle");
    }
    return light;
}

int readMaterialName(const Object& o, const MaterialIndex& materials) {
    const Node node = o.need("material");
    const std::string name = node.text();
    const auto found = materials.find(name);
    if (found == materials.end()) node.fail("unknown material " + quotedText(name));
    return found->second;
}

// Where mesh files are found, and where their warnings go.
struct MeshFiles {
    const std::filesystem::path& baseDir;
    const Warnings& warn;
};

// scene-format.md: mesh `transform`. Every scale component must be non-zero (a zero would
// flatten the mesh and leave its normals undefined).
MeshTransform readTransform(const Object& t) {
    t.allowOnly(kTransformKeys);
    MeshTransform transform;
    if (auto v = t.get("translate")) transform.translate = v->vector();
    if (auto v = t.get("rotate")) transform.rotate = v->vector();
    if (auto v = t.get("scale")) {
        if (v->value().is_number()) {
            transform.scale = vec3(v->number());
            if (transform.scale.x == 0.0f) v->fail("must not be 0");
        } else if (v->value().is_array()) {
            transform.scale = v->vector();
            for (std::size_t i = 0; i < 3; ++i) {
                if (transform.scale[static_cast<int>(i)] == 0.0f)
                    v->element(i).fail("must not be 0");
            }
        } else {
            v->fail("must be a number or an array of 3 numbers");
        }
    }
    return transform;
}

void readMesh(const Object& o, const MaterialIndex& materials, const MeshFiles& files,
              Scene& scene) {
    o.allowOnly(kMeshKeys, "a mesh");
    const Node fileNode = o.need("file");
    const std::string file = fileNode.text();
    const std::string extension = lowercaseExtension(file);
    const bool gltf = extension == ".gltf" || extension == ".glb";
    if (!gltf && extension != ".obj")
        fileNode.fail("must be a .gltf, .glb or .obj file, not " + quotedText(file));
    MeshTransform transform;
    if (auto v = o.get("transform")) transform = readTransform(Object(*v));
    std::optional<int> material;
    if (o.get("material")) material = readMaterialName(o, materials);

    Mesh mesh;
    try {
        // A glTF file's lights and cameras are ignored here (scene-format.md).
        mesh = gltf ? loadGltf(files.baseDir / file, files.warn).mesh
                    : loadObj(files.baseDir / file, files.warn);
    } catch (const InputError& error) {
        fileNode.fail(error.what());  // "objects[2].file: models/box.obj:12: ..."
    }
    // README "Limits": one model's bound holds for the scene too, or a small scene naming
    // one large model many times would hold them all.
    if (mesh.triangles.size() > kMaxModelTriangles - scene.triangles.size()) {
        fileNode.fail("the scene's meshes have more than 2^26 triangles, umbra's limit");
    }
    if (!transformMesh(mesh, transformMatrix(transform))) {
        o.self().failAt("transform",
                        "moves a vertex of " + quotedText(file) + " out of float range");
    }
    addMesh(scene, mesh, material);
}

void readObject(const Object& o, const MaterialIndex& materials, const MeshFiles& files,
                Scene& scene) {
    o.allowOnly(kObjectKeys);
    switch (o.need("type").oneOf(kObjectTypes)) {
        case ObjectType::Sphere: {
            o.allowOnly(kSphereKeys, "a sphere");
            Sphere sphere;
            sphere.center = o.need("center").vector();
            sphere.radius = o.need("radius").positive();
            sphere.material = readMaterialName(o, materials);
            scene.spheres.push_back(sphere);
            break;
        }
        case ObjectType::Plane: {
            o.allowOnly(kPlaneKeys, "a plane");
            Plane plane;
            plane.point = o.need("point").vector();
            plane.normal = o.need("normal").direction();
            plane.material = readMaterialName(o, materials);
            scene.planes.push_back(plane);
            break;
        }
        case ObjectType::Triangle: {
            o.allowOnly(kTriangleKeys, "a triangle");
            Triangle triangle;
            const Node vertices = o.need("vertices");
            vertices.requireArray(3, "points");
            for (std::size_t i = 0; i < 3; ++i) triangle.vertices[i] = vertices.element(i).vector();
            if (auto normals = o.get("normals")) {
                normals->requireArray(3, "vectors");
                std::array<vec3, 3> n;
                for (std::size_t i = 0; i < 3; ++i) n[i] = normals->element(i).direction();
                triangle.normals = n;
            }
            triangle.material = readMaterialName(o, materials);
            scene.triangles.push_back(triangle);
            break;
        }
        case ObjectType::Mesh:
            readMesh(o, materials, files, scene);
            break;
    }
}

Scene readScene(const Object& root, const MeshFiles& files) {
    root.allowOnly(kRootKeys);
    Scene scene;
    scene.camera = readCamera(Object(root.need("camera")));
    if (auto v = root.get("background")) scene.background = v->colour();
    if (auto v = root.get("ambient")) scene.ambient = v->colour();
    if (auto v = root.get("samples")) scene.samples = readSamples(*v);
    if (auto v = root.get("shadowBias")) scene.shadowBias = v->nonNegative();
    if (auto v = root.get("output")) readOutput(Object(*v), scene);
    if (auto v = root.get("maxDepth")) scene.maxDepth = v->integer(0, kMaxDepth);

    MaterialIndex materials;
    if (auto v = root.get("materials")) readMaterials(Object(*v), scene, materials);
    if (auto v = root.get("lights")) {
        for (std::size_t i = 0; i < v->arraySize(); ++i) {
            scene.lights.push_back(readLight(Object(v->element(i))));
        }
    }
    if (auto v = root.get("objects")) {
        for (std::size_t i = 0; i < v->arraySize(); ++i) {
            readObject(Object(v->element(i)), materials, files, scene);
        }
    }
    return scene;
}

}  // namespace

Scene parseSceneJson(std::string_view text, const std::string& fileName,
                     const std::filesystem::path& baseDir, const Warnings& warn) {
    const json tree = parseTree(text, fileName);
    return readScene(Object(Node(tree, "", fileName)), MeshFiles{baseDir, warn});
}

Scene loadSceneJson(const std::filesystem::path& file, const Warnings& warn) {
    const std::string fileName = file.string();
    return parseSceneJson(readFileBounded(file, fileName, kSceneFileLimit), fileName,
                          file.parent_path(), warn);
}

}  // namespace umbra
