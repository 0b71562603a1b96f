// Mirrors shaders/material.glsl
#include "reference/material.h"

#include "pack/pack.h"
#include "reference/texture.h"

namespace umbra::reference {

// A material's terms at a point of its surface (shading.md §3a, §3b, §8), from the point's
// texture coordinates (xy = set 0, zw = set 1) and vertex colour.

// --- shading.md §3a, §2a: the base colour, diffuse ⊗ Cv ⊗ texel, its w the coverage α ---
vec4 baseColor(const PackedScene& scene, const Material& material, vec4 texcoords, vec4 color) {
    vec4 base = material.diffuse * color;
    if (hasTexture(material.textures.x, gpu::kSceneBaseColorTextures)) {
        base = base * sampleTexture(scene, material.textures.x, texcoords, gpu::kTexelsSrgb);
    }
    return base;
}

// Whether a material is glTF's metallic-roughness one (§8), its terms derived at each point.
bool isMetallicRoughness(const Material& material) {
    return (material.info.z & gpu::kMaterialMetallicRoughness) != 0;
}

// --- shading.md §3b, §8: a glTF material's metallic (x), roughness (y) and transmission (z):
// its factors times the metallic-roughness texture's blue and green, the transmission
// texture's red ---
vec3 metallicRoughnessAt(const PackedScene& scene, const Material& material, vec4 texcoords) {
    vec3 factors = vec3(material.metallicRoughness);
    if (hasTexture(material.dataTextures.x, gpu::kSceneMetallicRoughnessTextures)) {
        const vec4 texel =
            sampleTexture(scene, material.dataTextures.x, texcoords, gpu::kTexelsLinear);
        factors.x = factors.x * texel.z;
        factors.y = factors.y * texel.y;
    }
    if (hasTexture(material.dataTextures.y, gpu::kSceneTransmissionTextures)) {
        factors.z = factors.z *
                    sampleTexture(scene, material.dataTextures.y, texcoords, gpu::kTexelsLinear).x;
    }
    return factors;
}

// --- shading.md §8: k_t = base * transmission * (1 - metallic) ---
vec3 transmittedColor(vec3 base, vec3 metallicRoughness) {
    return base * (metallicRoughness.z * (1.0f - metallicRoughness.x));
}

// --- shading.md §3a, §3b, §8: the material with its textures and the vertex colour applied:
// A_M, D_M (w = α), S_M and shininess, E_M, k_r and f90, k_t, as §3, §4 and §7 use them.
// A glTF material's are derived here from its base colour, metallic and roughness ---
Material materialAtSurface(const PackedScene& scene, const Material& material, vec4 texcoords,
                           vec4 color) {
    vec4 texel = vec4(1.0f);
    if (hasTexture(material.textures.x, gpu::kSceneBaseColorTextures)) {
        texel = sampleTexture(scene, material.textures.x, texcoords, gpu::kTexelsSrgb);
    }
    Material terms = material;
    terms.diffuse = material.diffuse * color * texel;
    const vec3 base = vec3(terms.diffuse);
    if (!isMetallicRoughness(material)) {
        terms.ambient = vec4(vec3(material.ambient) * vec3(color) * vec3(texel), material.ambient.w);
    } else if ((material.info.z & gpu::kMaterialUnlit) == 0) {
        const vec3 factors = metallicRoughnessAt(scene, material, texcoords);
        const float metallic = factors.x;
        const float roughness = factors.y;
        terms.diffuse = vec4(base * ((1.0f - metallic) * (1.0f - factors.z)), terms.diffuse.w);
        terms.ambient = vec4(vec3(terms.diffuse), material.ambient.w);
        // mix(0.04, base, metallic), written out: GLSL compilers may rewrite mix().
        const vec3 specular = vec3(0.04f) * (1.0f - metallic) + base * metallic;
        const float roughness2 = roughness * roughness;
        const float shininess = 2.0f / max(roughness2 * roughness2, 1e-6f) - 2.0f;
        terms.specular = vec4(specular, clamp(shininess, 1.0f, 1000.0f));
        const float smoothness = (1.0f - roughness) * (1.0f - roughness);
        terms.reflective = vec4(specular * smoothness, smoothness);
        terms.transmissive = vec4(transmittedColor(base, factors), material.transmissive.w);
    }
    if (hasTexture(material.textures.w, gpu::kSceneOcclusionTextures)) {
        const float occlusion =
            sampleTexture(scene, material.textures.w, texcoords, gpu::kTexelsLinear).x;
        terms.ambient = vec4(vec3(terms.ambient) *
                                 (1.0f + material.metallicRoughness.w * (occlusion - 1.0f)),
                             terms.ambient.w);
    }
    if (hasTexture(material.textures.y, gpu::kSceneEmissiveTextures)) {
        const vec4 emissive =
            sampleTexture(scene, material.textures.y, texcoords, gpu::kTexelsSrgb);
        terms.emissive = vec4(vec3(material.emissive) * vec3(emissive), material.emissive.w);
    }
    return terms;
}

}  // namespace umbra::reference
