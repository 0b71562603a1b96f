// Mirrors host/reference/material.cpp
#ifndef UMBRA_MATERIAL_GLSL
#define UMBRA_MATERIAL_GLSL

#include "layout.h"
#include "texture.glsl"

// A material's terms at a point of its surface (shading.md §3a, §3b, §8), from the point's
// texture coordinates (xy = set 0, zw = set 1) and vertex colour.

// --- shading.md §3a, §2a: the base colour, diffuse ⊗ Cv ⊗ texel, its w the coverage α ---
precise vec4 baseColor(Material material, vec4 texcoords, vec4 color) {
    precise vec4 base = material.diffuse * color;
    if (hasTexture(material.textures.x, kSceneBaseColorTextures)) {
        base = base * sampleTexture(material.textures.x, texcoords, kTexelsSrgb);
    }
    return base;
}

// Whether a material is glTF's metallic-roughness one (§8), its terms derived at each point.
bool isMetallicRoughness(Material material) {
    return sceneHas(kSceneMetallicRoughness) && (material.info.z & kMaterialMetallicRoughness) != 0;
}

// --- shading.md §3b, §8: a glTF material's metallic (x), roughness (y) and transmission (z):
// its factors times the metallic-roughness texture's blue and green, the transmission
// texture's red ---
precise vec3 metallicRoughnessAt(Material material, vec4 texcoords) {
    precise vec3 factors = vec3(material.metallicRoughness);
    if (hasTexture(material.dataTextures.x, kSceneMetallicRoughnessTextures)) {
        precise vec4 texel = sampleTexture(material.dataTextures.x, texcoords, kTexelsLinear);
        factors.x = factors.x * texel.z;
        factors.y = factors.y * texel.y;
    }
    if (hasTexture(material.dataTextures.y, kSceneTransmissionTextures)) {
        factors.z =
            factors.z * sampleTexture(material.dataTextures.y, texcoords, kTexelsLinear).x;
    }
    return factors;
}

// --- shading.md §8: k_t = base * transmission * (1 - metallic) ---
precise vec3 transmittedColor(vec3 base, vec3 metallicRoughness) {
    return base * (metallicRoughness.z * (1.0 - metallicRoughness.x));
}

// --- shading.md §3a, §3b, §8: the material with its textures and the vertex colour applied:
// A_M, D_M (w = α), S_M and shininess, E_M, k_r and f90, k_t, as §3, §4 and §7 use them.
// A glTF material's are derived here from its base colour, metallic and roughness ---
Material materialAtSurface(Material material, vec4 texcoords, vec4 color) {
    precise vec4 texel = vec4(1.0);
    if (hasTexture(material.textures.x, kSceneBaseColorTextures)) {
        texel = sampleTexture(material.textures.x, texcoords, kTexelsSrgb);
    }
    precise Material terms = material;
    terms.diffuse = material.diffuse * color * texel;
    precise vec3 base = vec3(terms.diffuse);
    if (!isMetallicRoughness(material)) {
        terms.ambient.xyz = vec3(material.ambient) * vec3(color) * vec3(texel);
    } else if ((material.info.z & kMaterialUnlit) == 0) {
        precise vec3 factors = metallicRoughnessAt(material, texcoords);
        precise float metallic = factors.x;
        precise float roughness = factors.y;
        terms.diffuse.xyz = base * ((1.0 - metallic) * (1.0 - factors.z));
        terms.ambient.xyz = vec3(terms.diffuse);
        // mix(0.04, base, metallic), written out: GLSL compilers may rewrite mix().
        precise vec3 specular = vec3(0.04) * (1.0 - metallic) + base * metallic;
        precise float roughness2 = roughness * roughness;
        precise float shininess = 2.0 / max(roughness2 * roughness2, 1e-6) - 2.0;
        terms.specular = vec4(specular, clamp(shininess, 1.0, 1000.0));
        precise float smoothness = (1.0 - roughness) * (1.0 - roughness);
        terms.reflective = vec4(specular * smoothness, smoothness);
        terms.transmissive.xyz = transmittedColor(base, factors);
    }
    if (hasTexture(material.textures.w, kSceneOcclusionTextures)) {
        precise float occlusion =
            sampleTexture(material.textures.w, texcoords, kTexelsLinear).x;
        terms.ambient.xyz =
            vec3(terms.ambient) * (1.0 + material.metallicRoughness.w * (occlusion - 1.0));
    }
    if (hasTexture(material.textures.y, kSceneEmissiveTextures)) {
        precise vec4 emissive = sampleTexture(material.textures.y, texcoords, kTexelsSrgb);
        terms.emissive.xyz = vec3(material.emissive) * vec3(emissive);
    }
    return terms;
}

#endif
