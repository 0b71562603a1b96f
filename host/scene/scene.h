#pragma once
// The meaning of a scene, whatever file it came from (DESIGN.md "The flow"). Loaders fill
// it in; pack() flattens it for the backends. Defaults are scene-format.md's.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "base/encoding.h"

namespace umbra {

using glm::vec2;
using glm::vec3;
using glm::vec4;

enum class Projection { Perspective, Orthographic };
enum class ShadingModel { Phong, Blinn };
enum class LightType { Point, Spot, Directional };
enum class Wrap { Repeat, Clamp, Mirror };  // shading.md §3a, per texture axis
enum class Filter { Linear, Nearest };         // shading.md §3a
enum class AlphaMode { Opaque, Mask, Blend };  // shading.md §2a
enum class ToneMap { Clamp, None, Reinhard, Aces, PbrNeutral };  // shading.md §5

struct Camera {
    vec3 position{0.0f, 0.0f, 0.0f};
    vec3 target{0.0f, 0.0f, -1.0f};
    vec3 up{0.0f, 1.0f, 0.0f};
    float fov = 45.0f;  // vertical, degrees
    Projection projection = Projection::Perspective;
    float orthoHeight = 0.0f;  // orthographic only
    int width = 640;
    int height = 480;
};

// shading.md §3a: glTF's KHR_texture_transform of one texture reference,
// u' = cos(r) sx u + sin(r) sy v + ox, v' = -sin(r) sx u + cos(r) sy v + oy.
struct TextureTransform {
    vec2 offset{0.0f, 0.0f};
    float rotation = 0.0f;  // radians
    vec2 scale{1.0f, 1.0f};
    bool operator==(const TextureTransform&) const = default;
};

// A material's use of a texture: which one (an index into Scene::textures, -1: none), read
// through which of a triangle's texture coordinate sets, transformed how.
struct TextureReference {
    int texture = -1;
    int texCoord = 0;
    TextureTransform transform;
    bool used() const { return texture >= 0; }
};

// shading.md §8: the factors of a glTF metallic-roughness material. With them, `diffuse` and
// `alpha` are glTF's baseColorFactor, and D_M, A_M, S_M, shininess, k_r, f90 and k_t are
// derived at every hit (textures vary the inputs); the material's own values of those are not
// used.
struct MetallicRoughness {
    float metallic = 1.0f;      // metallicFactor
    float roughness = 1.0f;     // roughnessFactor
    float transmission = 0.0f;  // KHR_materials_transmission's transmissionFactor
};

struct Material {
    std::string name;
    vec3 ambient{0.8f, 0.8f, 0.8f};  // the loader sets it to `diffuse` when absent
    vec3 diffuse{0.8f, 0.8f, 0.8f};
    vec3 specular{0.0f, 0.0f, 0.0f};
    vec3 emissive{0.0f, 0.0f, 0.0f};
    float shininess = 1.0f;
    ShadingModel model = ShadingModel::Phong;
    // shading.md §3a, §3b: the textures. Colour textures are sRGB-encoded, the others (§3b)
    // linear data.
    TextureReference diffuseTexture;  // base colour, its alpha coverage (§2a)
    TextureReference emissiveTexture;
    TextureReference normalTexture;
    float normalScale = 1.0f;
    TextureReference occlusionTexture;  // red channel
    float occlusionStrength = 1.0f;
    std::optional<MetallicRoughness> metallicRoughness;  // glTF materials (§8)
    TextureReference metallicRoughnessTexture;  // §3b: metallic in blue, roughness in green
    TextureReference transmissionTexture;       // §8: its red channel
    // shading.md §7: mirror reflection k_r (absent with fresnel: F0 comes from ior, so
    // "given" is kept apart from the value), transmission k_t, and how they are weighted.
    std::optional<vec3> reflective;
    vec3 transmissive{0.0f, 0.0f, 0.0f};
    float ior = 1.5f;
    bool thin = false;
    bool fresnel = false;
    float f90 = 1.0f;  // Schlick's reflectance at grazing angles; below 1 only for glTF (§8)
    // shading.md §2a: coverage and sides.
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alpha = 1.0f;
    float alphaCutoff = 0.5f;
    bool doubleSided = true;
    bool unlit = false;  // shading.md §3: lit = D_M
};

// Every texture reference of a material, for code that treats them alike.
std::array<TextureReference*, 6> textureReferences(Material& material);
std::array<const TextureReference*, 6> textureReferences(const Material& material);

// An 8-bit sRGB-encoded RGBA picture, row 0 at the top (v = 0, shading.md §3a).
struct TextureImage {
    std::string name;  // the file or glTF image it came from, for messages
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  // width * height * 4 bytes
};

// An image and how texture coordinates outside [0, 1] reach it (glTF's texture + sampler).
struct Texture {
    int image = 0;  // index into Scene::images
    Wrap wrapS = Wrap::Repeat;
    Wrap wrapT = Wrap::Repeat;
    Filter filter = Filter::Linear;  // glTF's magFilter (minFilter: no mipmaps)
};

struct Light {
    LightType type = LightType::Point;
    vec3 position{0.0f, 0.0f, 0.0f};    // point, spot
    vec3 direction{0.0f, -1.0f, 0.0f};  // spot, directional; any non-zero length
    vec3 diffuse{1.0f, 1.0f, 1.0f};
    vec3 specular{1.0f, 1.0f, 1.0f};
    vec3 attenuation{1.0f, 0.0f, 0.0f};  // kc, kl, kq
    std::optional<float> range;
    float innerAngle = 0.0f;  // spot half-angles, degrees
    float outerAngle = 0.0f;
};

// Primitives refer to materials by index into Scene::materials.
struct Sphere {
    vec3 center{0.0f, 0.0f, 0.0f};
    float radius = 1.0f;
    int material = 0;
};

struct Plane {
    vec3 point{0.0f, 0.0f, 0.0f};
    vec3 normal{0.0f, 1.0f, 0.0f};
    int material = 0;
};

// Texture coordinate sets a triangle can carry (glTF TEXCOORD_0 and TEXCOORD_1).
inline constexpr int kTexCoordSets = 2;

struct Triangle {
    vec3 vertices[3];
    std::optional<std::array<vec3, 3>> normals;  // vertex normals; absent: the face normal
    int material = 0;
    // Per corner, v = 0 at the top of the image (shading.md §3a); absent: (0, 0).
    std::optional<std::array<vec2, 3>> texcoords[kTexCoordSets] = {};
    std::optional<std::array<vec3, 3>> colors = {};  // linear vertex colours; absent: white
    std::optional<std::array<float, 3>> alphas = {};  // their alpha (shading.md §2a); absent: 1
    // glTF TANGENT per corner (shading.md §3b): xyz the tangent, w the bitangent's sign.
    // Absent: a normal map derives the tangent from the triangle and its uvs.
    std::optional<std::array<vec4, 3>> tangents = {};
};

struct Scene {
    Camera camera;
    vec3 background{0.0f, 0.0f, 0.0f};
    vec3 ambient{0.0f, 0.0f, 0.0f};
    int samples = 1;  // a perfect square
    float shadowBias = 1e-4f;
    Encoding encoding = Encoding::Linear;
    float exposure = 0.0f;  // stops (shading.md §5)
    ToneMap toneMap = ToneMap::Clamp;
    int maxDepth = 4;  // secondary-ray depth (shading.md §7), 0..kMaxDepth
    std::vector<Material> materials;
    std::vector<TextureImage> images;
    std::vector<Texture> textures;
    std::vector<Light> lights;
    std::vector<Sphere> spheres;
    std::vector<Plane> planes;
    std::vector<Triangle> triangles;
};

inline constexpr int kMaxImageSize = 16384;  // scene-format.md: width, height in 1..16384
inline constexpr int kMaxSamples = 1024;     // umbra's own cap (32x32): the spec gives none
inline constexpr int kMaxDepth = 8;          // scene-format.md: maxDepth in 0..8
inline constexpr float kMaxExposure = 20.0f;  // scene-format.md: exposure in [-20, 20] stops
// umbra's own cap on a scene's lights (README "Limits"): each costs a shadow ray per hit, so
// far more would never finish, and a small file must not be able to ask for them.
inline constexpr std::size_t kMaxLights = 65536;
// The message of a refusal for more than kMaxLights lights.
inline constexpr const char* kTooManyLights =
    "more than 65536 lights, umbra's limit (each costs a shadow ray per hit)";

// n for samples = n*n (shading.md §1), or 0 when samples is not a perfect square in
// 1..kMaxSamples.
int samplesPerAxis(int samples);

// Where loaders send warnings (a texture ignored, a missing .mtl file): one line each,
// without the "umbra: warning: " that printWarning adds.
using Warnings = std::function<void(const std::string&)>;
void printWarning(const std::string& message);

// What to take from a glTF file rendered on its own (cli.md --scene, --camera; README
// --time, --animation). Empty: its default scene, its first camera, the static pose.
struct GltfOptions {
    std::optional<int> scene;      // an index into its `scenes`
    std::optional<int> camera;     // the N-th camera its scene meets, depth first
    std::optional<double> time;    // seconds: sample an animation there before skinning
    std::optional<int> animation;  // which one (default 0); only with `time`
    bool empty() const { return !scene && !camera && !time && !animation; }
};

// Loads a scene file, choosing the loader by extension: a .json scene, or an .obj model
// with the default framing and lights of framing.h. Throws InputError with one line
// naming the file (and the JSON path, or the line, where there is one). `gltf` applies to
// a .gltf / .glb file only: for any other it is an InputError naming the first flag set.
Scene loadScene(const std::filesystem::path& file, const Warnings& warn = printWarning,
                const GltfOptions& gltf = {});

// The built-in default scene (scenes/default.json, embedded at build time).
Scene defaultScene();

}  // namespace umbra
