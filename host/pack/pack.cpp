#include "pack/pack.h"

#include <cmath>
#include <cstddef>
#include <string>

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

// shading.md §7: whether any hit of the scene can have a child ray.
int spawnsRays(const Scene& scene) {
    for (const Material& material : scene.materials) {
        // With fresnel even F0 = 0 reflects, towards f90 at grazing angles.
        const bool reflects =
            material.fresnel || material.reflective.value_or(vec3(0.0f)) != vec3(0.0f);
        const bool transmits = material.transmissive != vec3(0.0f);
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
    for (int code = 0; code < 256; ++code) {
        // The sRGB transfer function (IEC 61966-2-1), in double, rounded once to float.
        const double c = code / 255.0;
        const double linear = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
        uniforms.srgbToLinear[code / 4][code % 4] = static_cast<float>(linear);
    }
    return uniforms;
}

bool hasAttributes(const Triangle& triangle) {
    return triangle.colors || triangle.alphas || triangle.texcoords[0] || triangle.texcoords[1];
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
    if (material.alphaMode == AlphaMode::Blend || material.transmissive != vec3(0.0f)) {
        tests |= gpu::kSurfaceTranslucent;
    }
    return tests;
}

gpu::Triangle packTriangle(const Triangle& triangle, int attributes, int tests) {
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
    packed.info = ivec4(triangle.material, triangle.normals ? 1 : 0, attributes, tests);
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

// Every image once, texel after texel, and each texture's place in them.
void packTextures(const Scene& scene, PackedScene& packed) {
    // Texel offsets travel as int.
    constexpr std::size_t kMaxTexels = std::size_t{1} << 30;
    std::size_t total = 0;
    for (const TextureImage& image : scene.images) total += image.rgba.size() / 4;
    if (total > kMaxTexels) {
        throw InputError("the scene's textures have " + std::to_string(total) +
                         " texels; umbra packs at most 2^30");
    }
    std::vector<int> firstTexel;
    packed.texels.reserve(total);
    for (const TextureImage& image : scene.images) {
        firstTexel.push_back(static_cast<int>(packed.texels.size()));
        for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
            packed.texels.push_back(
                std::uint32_t{image.rgba[i]} | std::uint32_t{image.rgba[i + 1]} << 8 |
                std::uint32_t{image.rgba[i + 2]} << 16 | std::uint32_t{image.rgba[i + 3]} << 24);
        }
    }
    for (const Texture& texture : scene.textures) {
        const TextureImage& image = scene.images[static_cast<std::size_t>(texture.image)];
        packed.textures.push_back({ivec4(image.width, image.height,
                                         firstTexel[static_cast<std::size_t>(texture.image)], 0),
                                   ivec4(packWrap(texture.wrapS), packWrap(texture.wrapT), 0, 0)});
    }
}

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

gpu::Material packMaterial(const Material& material) {
    gpu::Material packed{};
    packed.ambient = vec4(material.ambient, 0.0f);
    packed.diffuse = vec4(material.diffuse, material.alpha);
    packed.specular = vec4(material.specular, material.shininess);
    packed.emissive = vec4(material.emissive, material.alphaCutoff);
    packed.reflective = vec4(reflectance(material), material.f90);
    packed.transmissive = vec4(material.transmissive, material.ior);
    const int flags = (material.thin ? gpu::kMaterialThin : 0) |
                      (material.fresnel ? gpu::kMaterialFresnel : 0) |
                      (material.unlit ? gpu::kMaterialUnlit : 0);
    packed.info =
        ivec4(material.model == ShadingModel::Blinn ? gpu::kModelBlinn : gpu::kModelPhong,
              packAlphaMode(material.alphaMode), flags, 0);
    packed.textures =
        ivec4(material.diffuseTexture.used() ? material.diffuseTexture.texture : gpu::kNoTexture,
              material.diffuseTexture.texCoord,
              material.emissiveTexture.used() ? material.emissiveTexture.texture : gpu::kNoTexture,
              material.emissiveTexture.texCoord);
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
            }
            const int tests =
                surfaceTests(scene.materials[static_cast<std::size_t>(triangle.material)], true);
            packed.uniforms.tracing.z |= tests;
            packed.triangles.push_back(packTriangle(triangle, attributes, tests));
        }
    }
    packed.bvhNodes = std::move(bvh.nodes);
    packed.bvhStats = bvh.stats;
    packed.uniforms.bvh = ivec4(static_cast<int>(packed.bvhNodes.size()), 0, 0, 0);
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
    for (const Material& material : scene.materials) {
        packed.materials.push_back(packMaterial(material));
    }
    for (const Light& light : scene.lights) {
        packed.lights.push_back(packLight(light));
    }
    packTextures(scene, packed);
    packBvh(scene, packed);
    return packed;
}

}  // namespace umbra
