#include "pack/pack.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <tuple>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "base/errors.h"

namespace umbra {

using glm::ivec4;
using glm::vec4;

namespace {

static_assert(kMaxDepth == gpu::kMaxRayDepth, "scene.h and layout.h must agree on maxDepth");

int packToneMap(ToneMap toneMap) {
    switch (toneMap) {
        case ToneMap::Clamp:
            return gpu::kToneMapClamp;
        case ToneMap::None:
            return gpu::kToneMapNone;
        case ToneMap::Reinhard:
            return gpu::kToneMapReinhard;
        case ToneMap::Aces:
            return gpu::kToneMapAces;
        case ToneMap::PbrNeutral:
            return gpu::kToneMapPbrNeutral;
    }
    return gpu::kToneMapClamp;
}

// shading.md §8: a glTF material reflects unless it is fully rough (k_r and f90 are 0 at
// roughness 1, which a texture can only lower), and transmits with a transmission factor.
bool reflects(const Material& material) {
    if (material.metallicRoughness) {
        return material.metallicRoughness->roughness < 1.0f ||
               material.metallicRoughnessTexture.used();
    }
    // With fresnel even F0 = 0 reflects, towards f90 at grazing angles.
    return material.fresnel || material.reflective.value_or(vec3(0.0f)) != vec3(0.0f);
}

bool transmits(const Material& material) {
    if (material.metallicRoughness) return material.metallicRoughness->transmission > 0.0f;
    return material.transmissive != vec3(0.0f);
}

// shading.md §7: whether any hit of the scene can have a child ray.
int spawnsRays(const Scene& scene) {
    for (const Material& material : scene.materials) {
        const bool reflects = umbra::reflects(material);
        const bool transmits = umbra::transmits(material);
        if (material.alphaMode == AlphaMode::Blend) return 1;
        if (!material.unlit && (reflects || transmits) && scene.maxDepth > 0) return 1;
    }
    return 0;
}

gpu::SceneUniforms packUniforms(const Scene& scene) {
    const Camera& camera = scene.camera;
    // shading.md §1: the camera basis.
    const vec3 forward = glm::normalize(camera.target - camera.position);
    const vec3 right = glm::normalize(glm::cross(forward, camera.up));
    const vec3 up = glm::cross(right, forward);
    const bool orthographic = camera.projection == Projection::Orthographic;
    const float h =
        orthographic ? camera.orthoHeight / 2.0f : std::tan(glm::radians(camera.fov) / 2.0f);

    gpu::SceneUniforms uniforms{};
    uniforms.cameraPosition = vec4(camera.position, h);
    uniforms.cameraRight = vec4(right, 0.0f);
    uniforms.cameraUp = vec4(up, 0.0f);
    uniforms.cameraForward = vec4(forward, 0.0f);
    uniforms.background = vec4(scene.background, 0.0f);
    uniforms.ambient = vec4(scene.ambient, scene.shadowBias);
    uniforms.image =
        ivec4(camera.width, camera.height, samplesPerAxis(scene.samples),
              orthographic ? gpu::kProjectionOrthographic : gpu::kProjectionPerspective);
    uniforms.counts =
        ivec4(static_cast<int>(scene.spheres.size()), static_cast<int>(scene.planes.size()),
              static_cast<int>(scene.triangles.size()), static_cast<int>(scene.lights.size()));
    uniforms.options = ivec4(gpu::kAovNone, 0, 0, 0);
    // shading.md §5: c * 2^exposure; exp2 is exact for whole stops.
    uniforms.exposure = vec4(std::exp2(scene.exposure), 0.0f, 0.0f, 0.0f);
    uniforms.tracing = ivec4(packToneMap(scene.toneMap), scene.maxDepth, 0, spawnsRays(scene));
    // tracing.z: pack(), primitive by primitive
    return uniforms;
}

bool hasAttributes(const Triangle& triangle) {
    return triangle.colors || triangle.alphas || triangle.texcoords[0] || triangle.texcoords[1] ||
           triangle.tangents;
}

gpu::TriangleTangents packTangents(const Triangle& triangle) {
    if (!triangle.tangents) return {};
    const std::array<vec4, 3>& t = *triangle.tangents;
    return {t[0], t[1], t[2]};
}

gpu::TriangleAttributes packAttributes(const Triangle& triangle) {
    gpu::TriangleAttributes packed{};
    vec4* texcoords[3] = {&packed.texcoords0, &packed.texcoords1, &packed.texcoords2};
    vec4* colors[3] = {&packed.color0, &packed.color1, &packed.color2};
    for (std::size_t k = 0; k < 3; ++k) {
        const glm::vec2 set0 =
            triangle.texcoords[0] ? (*triangle.texcoords[0])[k] : glm::vec2(0.0f);
        const glm::vec2 set1 =
            triangle.texcoords[1] ? (*triangle.texcoords[1])[k] : glm::vec2(0.0f);
        *texcoords[k] = vec4(set0, set1);
        *colors[k] = vec4(triangle.colors ? (*triangle.colors)[k] : vec3(1.0f),
                          triangle.alphas ? (*triangle.alphas)[k] : 1.0f);
    }
    return packed;
}

// shading.md §2a, §4: what a candidate intersection with a primitive of this material must
// be tested for (layout.h kSurface*).
int surfaceTests(const Material& material, bool triangle) {
    int tests = 0;
    if (triangle && !material.doubleSided) tests |= gpu::kSurfaceSingleSided;
    if (material.alphaMode == AlphaMode::Mask) tests |= gpu::kSurfaceMasked;
    if (material.alphaMode == AlphaMode::Blend || transmits(material)) {
        tests |= gpu::kSurfaceTranslucent;
    }
    return tests;
}

gpu::Triangle packTriangle(const Triangle& triangle, const Material& material, int attributes,
                           int tests) {
    gpu::Triangle packed{};
    packed.vertex0 = vec4(triangle.vertices[0], 0.0f);
    packed.vertex1 = vec4(triangle.vertices[1], 0.0f);
    packed.vertex2 = vec4(triangle.vertices[2], 0.0f);
    if (triangle.normals) {
        // shading.md §2 interpolates the vertex normals as given and normalizes after.
        packed.normal0 = vec4((*triangle.normals)[0], 0.0f);
        packed.normal1 = vec4((*triangle.normals)[1], 0.0f);
        packed.normal2 = vec4((*triangle.normals)[2], 0.0f);
    }
    const int flags = (triangle.normals ? gpu::kTriangleVertexNormals : 0) |
                      (triangle.tangents ? gpu::kTriangleTangents : 0) |
                      (material.normalTexture.used() ? gpu::kTriangleNormalMapped : 0);
    packed.info = ivec4(triangle.material, flags, attributes, tests);
    return packed;
}

int packWrap(Wrap wrap) {
    switch (wrap) {
        case Wrap::Repeat:
            return gpu::kWrapRepeat;
        case Wrap::Clamp:
            return gpu::kWrapClamp;
        case Wrap::Mirror:
            return gpu::kWrapMirror;
    }
    return gpu::kWrapRepeat;
}

int packFilter(Filter filter) {
    return filter == Filter::Nearest ? gpu::kFilterNearest : gpu::kFilterLinear;
}

// Every image once, texel after texel; their first texels.
std::vector<int> packTexels(const Scene& scene, PackedScene& packed) {
    // Texel offsets travel as int.
    constexpr std::size_t kMaxTexels = std::size_t{1} << 30;
    std::size_t total = 0;
    for (const TextureImage& image : scene.images) total += image.rgba.size() / 4;
    if (total > kMaxTexels) {
        throw InputError("the scene's textures have " + std::to_string(total) +
                         " texels; umbra packs at most 2^30");
    }
    std::vector<int> firstTexel;
    packed.texels.reserve(gpu::kSrgbTableTexels + total);
    for (int code = 0; code < gpu::kSrgbTableTexels; ++code) {
        // The sRGB transfer function (IEC 61966-2-1), in double, rounded once to float.
        const double c = code / 255.0;
        const double linear = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
        packed.texels.push_back(glm::floatBitsToUint(static_cast<float>(linear)));
    }
    for (const TextureImage& image : scene.images) {
        firstTexel.push_back(static_cast<int>(packed.texels.size()));
        for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
            packed.texels.push_back(
                std::uint32_t{image.rgba[i]} | std::uint32_t{image.rgba[i + 1]} << 8 |
                std::uint32_t{image.rgba[i + 2]} << 16 | std::uint32_t{image.rgba[i + 3]} << 24);
        }
    }
    return firstTexel;
}

// The GPU Textures: one per distinct use of a texture by the materials (its coordinate set,
// transform and decoding come with it, layout.h), each packed once.
class TextureUses {
public:
    TextureUses(const Scene& scene, PackedScene& packed)
        : scene(scene), packed(packed), firstTexel(packTexels(scene, packed)) {}

    // The index of this use in packed.textures, or kNoTexture; `decoding` is kTexelsSrgb for
    // colour textures, kTexelsLinear for data (shading.md §3a).
    int index(const TextureReference& reference, int decoding) {
        if (!reference.used()) return gpu::kNoTexture;
        const TextureTransform& t = reference.transform;
        const auto key = std::make_tuple(reference.texture, reference.texCoord, t.offset.x,
                                         t.offset.y, t.rotation, t.scale.x, t.scale.y, decoding);
        const auto [slot, added] = uses.emplace(key, static_cast<int>(packed.textures.size()));
        if (added) packed.textures.push_back(packTexture(reference, decoding));
        return slot->second;
    }

private:
    gpu::Texture packTexture(const TextureReference& reference, int decoding) const {
        const Texture& texture = scene.textures[static_cast<std::size_t>(reference.texture)];
        const auto image = static_cast<std::size_t>(texture.image);
        const TextureImage& pixels = scene.images[image];
        // shading.md §3a's transform, its coefficients in double, rounded once.
        const TextureTransform& t = reference.transform;
        const double c = std::cos(static_cast<double>(t.rotation));
        const double s = std::sin(static_cast<double>(t.rotation));
        const double sx = t.scale.x;
        const double sy = t.scale.y;
        return {ivec4(pixels.width, pixels.height, firstTexel[image], reference.texCoord),
                ivec4(packWrap(texture.wrapS), packWrap(texture.wrapT),
                      packFilter(texture.filter), decoding),
                vec4(static_cast<float>(c * sx), static_cast<float>(s * sy), t.offset.x, 0.0f),
                vec4(static_cast<float>(-s * sx), static_cast<float>(c * sy), t.offset.y, 0.0f)};
    }

    const Scene& scene;
    PackedScene& packed;
    std::vector<int> firstTexel;  // per image
    std::map<std::tuple<int, int, float, float, float, float, float, int>, int> uses;
};

int packAlphaMode(AlphaMode mode) {
    switch (mode) {
        case AlphaMode::Opaque:
            return gpu::kAlphaOpaque;
        case AlphaMode::Mask:
            return gpu::kAlphaMask;
        case AlphaMode::Blend:
            return gpu::kAlphaBlend;
    }
    return gpu::kAlphaOpaque;
}

// shading.md §7 step 1: with fresnel, F0 is k_r when the material gives it, else
// ((ior - 1) / (ior + 1))^2; the shader reads whichever applies from one slot.
vec3 reflectance(const Material& material) {
    if (material.reflective || !material.fresnel) return material.reflective.value_or(vec3(0.0f));
    const float r = (material.ior - 1.0f) / (material.ior + 1.0f);
    return vec3(r * r);
}

gpu::Material packMaterial(const Material& material, TextureUses& textures) {
    gpu::Material packed{};
    packed.ambient = vec4(material.ambient, material.normalScale);
    packed.diffuse = vec4(material.diffuse, material.alpha);
    packed.specular = vec4(material.specular, material.shininess);
    packed.emissive = vec4(material.emissive, material.alphaCutoff);
    packed.reflective = vec4(reflectance(material), material.f90);
    packed.transmissive = vec4(material.transmissive, material.ior);
    // shading.md §8: a glTF material is Blinn, with Fresnel, whatever its other fields say.
    const bool metallicRoughness = material.metallicRoughness.has_value();
    const MetallicRoughness factors = material.metallicRoughness.value_or(
        MetallicRoughness{0.0f, 0.0f, 0.0f});
    packed.metallicRoughness = vec4(factors.metallic, factors.roughness, factors.transmission,
                                    material.occlusionStrength);
    const int flags = (material.thin ? gpu::kMaterialThin : 0) |
                      (material.fresnel || metallicRoughness ? gpu::kMaterialFresnel : 0) |
                      (material.unlit ? gpu::kMaterialUnlit : 0) |
                      (metallicRoughness ? gpu::kMaterialMetallicRoughness : 0);
    const bool blinn = material.model == ShadingModel::Blinn || metallicRoughness;
    packed.info = ivec4(blinn ? gpu::kModelBlinn : gpu::kModelPhong,
                        packAlphaMode(material.alphaMode), flags, 0);
    // One at a time, so that the uses are numbered in this order.
    packed.textures.x = textures.index(material.diffuseTexture, gpu::kTexelsSrgb);
    packed.textures.y = textures.index(material.emissiveTexture, gpu::kTexelsSrgb);
    packed.textures.z = textures.index(material.normalTexture, gpu::kTexelsLinear);
    packed.textures.w = textures.index(material.occlusionTexture, gpu::kTexelsLinear);
    packed.dataTextures.x = textures.index(material.metallicRoughnessTexture, gpu::kTexelsLinear);
    packed.dataTextures.y = textures.index(material.transmissionTexture, gpu::kTexelsLinear);
    packed.dataTextures.z = gpu::kNoTexture;
    packed.dataTextures.w = gpu::kNoTexture;
    return packed;
}

int packLightType(LightType type) {
    switch (type) {
        case LightType::Point:
            return gpu::kLightPoint;
        case LightType::Spot:
            return gpu::kLightSpot;
        case LightType::Directional:
            return gpu::kLightDirectional;
    }
    return gpu::kLightPoint;
}

gpu::Light packLight(const Light& light) {
    gpu::Light packed{};
    packed.position = vec4(light.position, 0.0f);
    // shading.md §3: the spot's Ds is unit length; L = normalize(-direction) for
    // directional lights, the same as -normalize(direction).
    packed.direction = vec4(glm::normalize(light.direction), 0.0f);
    packed.diffuse = vec4(light.diffuse, 0.0f);
    packed.specular = vec4(light.specular, 0.0f);
    packed.attenuation = vec4(light.attenuation, light.range.value_or(0.0f));
    packed.cone = vec4(std::cos(glm::radians(light.innerAngle)),
                       std::cos(glm::radians(light.outerAngle)), 0.0f, 0.0f);
    packed.info = ivec4(packLightType(light.type), 0, 0, 0);
    return packed;
}

Box sphereBox(const Sphere& sphere) {
    return {sphere.center - vec3(sphere.radius), sphere.center + vec3(sphere.radius)};
}

Box triangleBox(const Triangle& triangle) {
    const vec3* v = triangle.vertices;
    return {glm::min(v[0], glm::min(v[1], v[2])), glm::max(v[0], glm::max(v[1], v[2]))};
}

// DESIGN.md: one BVH over every bounded primitive; planes stay outside. The triangles are
// reordered to leaf order, so a leaf's triangles lie side by side in memory.
void packBvh(const Scene& scene, PackedScene& packed) {
    const std::size_t sphereCount = scene.spheres.size();
    std::vector<Box> boxes;
    boxes.reserve(sphereCount + scene.triangles.size());
    for (const Sphere& sphere : scene.spheres) boxes.push_back(sphereBox(sphere));
    for (const Triangle& triangle : scene.triangles) boxes.push_back(triangleBox(triangle));
    Bvh bvh = buildBvh(boxes);

    const int firstTriangleId = static_cast<int>(sphereCount + scene.planes.size());
    packed.bvhPrimitives.reserve(bvh.order.size());
    packed.triangles.reserve(scene.triangles.size());
    bool tangents = false;
    for (const Triangle& triangle : scene.triangles) tangents = tangents || triangle.tangents;
    for (std::uint32_t primitive : bvh.order) {
        if (primitive < sphereCount) {
            packed.bvhPrimitives.push_back(static_cast<std::int32_t>(primitive));
        } else {
            packed.bvhPrimitives.push_back(firstTriangleId +
                                           static_cast<int>(packed.triangles.size()));
            const Triangle& triangle = scene.triangles[primitive - sphereCount];
            int attributes = gpu::kNoAttributes;
            if (hasAttributes(triangle)) {
                attributes = static_cast<int>(packed.triangleAttributes.size());
                packed.triangleAttributes.push_back(packAttributes(triangle));
                if (tangents) packed.triangleTangents.push_back(packTangents(triangle));
            }
            const Material& material =
                scene.materials[static_cast<std::size_t>(triangle.material)];
            const int tests = surfaceTests(material, true);
            packed.uniforms.tracing.z |= tests;
            packed.triangles.push_back(packTriangle(triangle, material, attributes, tests));
        }
    }
    packed.bvhNodes = std::move(bvh.nodes);
    packed.bvhStats = bvh.stats;
    packed.uniforms.bvh = ivec4(static_cast<int>(packed.bvhNodes.size()), 0, 0, 0);
}

// Whether the τ of a translucent surface of this material reads a texture (intersect.glsl
// lightThrough): a blended one's base colour, a glTF one's base colour, metallic-roughness
// and transmission.
bool samplesForLightThrough(const gpu::Material& material) {
    const bool metallicRoughness = (material.info.z & gpu::kMaterialMetallicRoughness) != 0;
    if (material.textures.x != gpu::kNoTexture &&
        (material.info.y == gpu::kAlphaBlend || metallicRoughness)) {
        return true;
    }
    return metallicRoughness && (material.dataTextures.x != gpu::kNoTexture ||
                                 material.dataTextures.y != gpu::kNoTexture);
}

// The kScene* bits of what the packed scene holds (layout.h), read from the arrays the
// shader reads.
int featuresOf(const PackedScene& packed) {
    int features = 0;
    auto add = [&](bool present, int feature) {
        if (present) features |= feature;
    };
    add(!packed.spheres.empty(), gpu::kSceneSpheres);
    add(!packed.planes.empty(), gpu::kScenePlanes);
    add(!packed.triangles.empty(), gpu::kSceneTriangles);
    add(!packed.triangleAttributes.empty(), gpu::kSceneTriangleAttributes);
    for (const gpu::TriangleAttributes& corners : packed.triangleAttributes) {
        add(corners.color0 != vec4(1.0f) || corners.color1 != vec4(1.0f) ||
                corners.color2 != vec4(1.0f),
            gpu::kSceneVertexColours);
    }
    // A primitive's material and its kSurface* bits: a shadow ray that meets it samples the
    // material's textures only where it is translucent.
    auto translucentTextures = [&](int material, int tests) {
        add((tests & gpu::kSurfaceTranslucent) != 0 &&
                samplesForLightThrough(packed.materials[static_cast<std::size_t>(material)]),
            gpu::kSceneTranslucentTextures);
    };
    for (const gpu::Sphere& sphere : packed.spheres) {
        translucentTextures(sphere.info.x, sphere.info.y);
    }
    for (const gpu::Plane& plane : packed.planes) {
        add((plane.info.y & gpu::kSurfaceMasked) != 0, gpu::kSceneMaskedPlanes);
        add((plane.info.y & gpu::kSurfaceTranslucent) != 0, gpu::kSceneTranslucentPlanes);
        translucentTextures(plane.info.x, plane.info.y);
    }
    for (const gpu::Triangle& triangle : packed.triangles) {
        add((triangle.info.y & gpu::kTriangleNormalMapped) != 0, gpu::kSceneNormalMaps);
        translucentTextures(triangle.info.x, triangle.info.w);
    }
    for (const gpu::Material& material : packed.materials) {
        add((material.info.z & gpu::kMaterialMetallicRoughness) != 0,
            gpu::kSceneMetallicRoughness);
        add(material.textures.x != gpu::kNoTexture, gpu::kSceneBaseColorTextures);
        add(material.textures.y != gpu::kNoTexture, gpu::kSceneEmissiveTextures);
        add(material.textures.w != gpu::kNoTexture, gpu::kSceneOcclusionTextures);
        add(material.dataTextures.x != gpu::kNoTexture, gpu::kSceneMetallicRoughnessTextures);
        add(material.dataTextures.y != gpu::kNoTexture, gpu::kSceneTransmissionTextures);
        add(material.info.x == gpu::kModelPhong, gpu::kScenePhongMaterials);
        add(material.info.x == gpu::kModelBlinn, gpu::kSceneBlinnMaterials);
    }
    for (const gpu::Texture& texture : packed.textures) {
        add(texture.sampling.z == gpu::kFilterLinear, gpu::kSceneBilinearFiltering);
        add(texture.sampling.z == gpu::kFilterNearest, gpu::kSceneNearestFiltering);
    }
    for (const gpu::Light& light : packed.lights) {
        add(light.info.x != gpu::kLightDirectional, gpu::kScenePositionalLights);
        add(light.info.x == gpu::kLightSpot, gpu::kSceneSpotLights);
        add(light.info.x == gpu::kLightDirectional, gpu::kSceneDirectionalLights);
    }
    const int toneMap = packed.uniforms.tracing.x;
    add(toneMap == gpu::kToneMapNone, gpu::kSceneToneMapNone);
    add(toneMap == gpu::kToneMapReinhard, gpu::kSceneToneMapReinhard);
    add(toneMap == gpu::kToneMapAces, gpu::kSceneToneMapAces);
    add(toneMap == gpu::kToneMapPbrNeutral, gpu::kSceneToneMapPbrNeutral);
    return features;
}

}  // namespace

PackedScene pack(const Scene& scene) {
    // Primitive ids travel as floats (the primitive AOV, PFM): exact up to 2^24.
    constexpr std::size_t kMaxPrimitives = std::size_t{1} << 24;
    const std::size_t primitives =
        scene.spheres.size() + scene.planes.size() + scene.triangles.size();
    if (primitives > kMaxPrimitives) {
        throw InputError("the scene has " + std::to_string(primitives) +
                         " primitives; umbra renders at most 16777216 (2^24)");
    }
    PackedScene packed;
    packed.uniforms = packUniforms(scene);
    auto testsOf = [&](int material) {
        const int tests = surfaceTests(scene.materials[static_cast<std::size_t>(material)], false);
        packed.uniforms.tracing.z |= tests;
        return tests;
    };
    for (const Sphere& sphere : scene.spheres) {
        packed.spheres.push_back({vec4(sphere.center, sphere.radius),
                                  ivec4(sphere.material, testsOf(sphere.material), 0, 0)});
    }
    for (const Plane& plane : scene.planes) {
        // shading.md §2 uses n as given for t and the parallel test; Ng = normalize(n).
        packed.planes.push_back({vec4(plane.point, 0.0f), vec4(plane.normal, 0.0f),
                                 ivec4(plane.material, testsOf(plane.material), 0, 0)});
    }
    TextureUses textures(scene, packed);
    for (const Material& material : scene.materials) {
        packed.materials.push_back(packMaterial(material, textures));
    }
    for (const Light& light : scene.lights) {
        packed.lights.push_back(packLight(light));
    }
    packBvh(scene, packed);
    packed.features = featuresOf(packed);
    return packed;
}

}  // namespace umbra
