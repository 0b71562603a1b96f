// glTF 2.0 materials (§3.9) in umbra's Phong terms (README "Meshes"), and their base colour
// and emissive textures: each texture and image is checked and decoded once, when a
// material first uses it.
#include "scene/gltf_materials.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include <glm/common.hpp>

#include "scene/image_decode.h"
#include "scene/scene_files.h"

namespace umbra {
namespace {

float clamp01(double value) {
    return static_cast<float>(std::clamp(value, 0.0, 1.0));
}

Material gltfMaterial(const std::vector<double>& baseColor, double metallic, double roughness,
                      const std::vector<double>& emissive, double emissiveStrength,
                      const std::string& name) {
    Material m;
    m.name = name;
    const vec3 base(clamp01(numberOr(baseColor, 0, 1.0)), clamp01(numberOr(baseColor, 1, 1.0)),
                    clamp01(numberOr(baseColor, 2, 1.0)));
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
    m.emissive = vec3(static_cast<float>(std::max(0.0, numberOr(emissive, 0, 0.0)) * strength),
                      static_cast<float>(std::max(0.0, numberOr(emissive, 1, 0.0)) * strength),
                      static_cast<float>(std::max(0.0, numberOr(emissive, 2, 0.0)) * strength));
    return m;
}

class MaterialReader {
public:
    MaterialReader(const tinygltf::Model& model, const std::string& fileName, const Warnings& warn,
                   const ImageFileReader& readImageFile, Mesh& mesh)
        : model(model), fileName(fileName), warn(warn), readImageFile(readImageFile), mesh(mesh) {}

    void readAll() {
        for (const auto& m : model.materials) mesh.materials.push_back(material(m));
    }

private:
    [[noreturn]] void fail(const std::string& what) const { failInput(fileName, what); }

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
        const std::string name = "material " + quotedText(m.name);
        material.diffuseTexture = texture(pbr.baseColorTexture, name + " baseColorTexture");
        material.emissiveTexture = texture(m.emissiveTexture, name + " emissiveTexture");
        if (!warnedMaps && (m.normalTexture.index >= 0 || m.occlusionTexture.index >= 0 ||
                            pbr.metallicRoughnessTexture.index >= 0)) {
            warn(fileName + ": umbra reads base colour and emissive textures only: ignoring " +
                 "normal, occlusion and metallic-roughness textures");
            warnedMaps = true;
        }
        return material;
    }

    // A material's texture: its index in mesh.textures (-1: none) and texture
    // coordinate set. Each image is decoded once, when a material first uses it.
    TextureReference texture(const tinygltf::TextureInfo& info, const std::string& name) {
        if (info.index < 0) return {};
        if (static_cast<std::size_t>(info.index) >= model.textures.size()) {
            fail(name + " names texture " + std::to_string(info.index) + ", but the file has " +
                 std::to_string(model.textures.size()));
        }
        if (info.texCoord < 0 || info.texCoord >= kTexCoordSets) {
            warn(fileName + ": " + name + " reads TEXCOORD_" + std::to_string(info.texCoord) +
                 "; umbra reads TEXCOORD_0 and TEXCOORD_1 only, so it is ignored");
            return {};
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
                return {};
            }
            Texture texture;
            texture.image = image(t.source, textureName);
            if (t.sampler >= 0) {
                if (static_cast<std::size_t>(t.sampler) >= model.samplers.size()) {
                    fail(textureName + " names sampler " + std::to_string(t.sampler) +
                         ", but the file has " + std::to_string(model.samplers.size()));
                }
                const tinygltf::Sampler& sampler =
                    model.samplers[static_cast<std::size_t>(t.sampler)];
                texture.wrapS = wrap(sampler.wrapS, textureName);
                texture.wrapT = wrap(sampler.wrapT, textureName);
            }
            textureSlots[key] = static_cast<int>(mesh.textures.size());
            mesh.textures.push_back(texture);
        }
        return {textureSlots[key], info.texCoord, {}};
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
                fail(name + " has an unknown wrap mode " + std::to_string(mode));
        }
    }

    int image(int index, const std::string& textureName) {
        if (index < 0 || static_cast<std::size_t>(index) >= model.images.size()) {
            fail(textureName + " names image " + std::to_string(index) + ", but the file has " +
                 std::to_string(model.images.size()));
        }
        const auto key = static_cast<std::size_t>(index);
        if (imageSlots.empty()) imageSlots.assign(model.images.size(), -1);
        if (imageSlots[key] < 0) {
            const tinygltf::Image& image = model.images[key];
            const std::string name =
                fileName + ": images[" + std::to_string(index) + "]" +
                (image.uri.empty() || image.uri.starts_with("data:") ? std::string()
                                                                     : " " + quotedText(image.uri));
            std::string file;
            if (image.image.empty() && !image.uri.empty() && !image.uri.starts_with("data:")) {
                file = readImageFile(image.uri);
            } else if (image.image.empty()) {
                fail(name.substr(fileName.size() + 2) + " has no data");
            }
            const std::string_view bytes =
                !file.empty() ? std::string_view(file)
                              : std::string_view(reinterpret_cast<const char*>(image.image.data()),
                                                 image.image.size());
            imageSlots[key] = static_cast<int>(mesh.images.size());
            mesh.images.push_back(decodeImage(bytes, name));
            decodedTexels += mesh.images.back().rgba.size() / 4;
            if (decodedTexels > kMaxModelTexels) {
                fail("the model's textures have more than 2^28 texels, umbra's limit");
            }
        }
        return imageSlots[key];
    }

    const tinygltf::Model& model;
    const std::string& fileName;
    const Warnings& warn;
    const ImageFileReader& readImageFile;
    Mesh& mesh;
    bool warnedMaps = false;
    bool warnedTransform = false;
    bool warnedSourceless = false;
    std::uint64_t decodedTexels = 0;
    std::vector<int> textureSlots;  // model.textures -> mesh.textures, -1: not yet
    std::vector<int> imageSlots;    // model.images -> mesh.images
};

}  // namespace

double numberOr(const std::vector<double>& values, std::size_t i, double fallback) {
    return i < values.size() && std::isfinite(values[i]) ? values[i] : fallback;
}

void readMaterials(const tinygltf::Model& model, const std::string& fileName, const Warnings& warn,
                   const ImageFileReader& readImageFile, Mesh& mesh) {
    MaterialReader(model, fileName, warn, readImageFile, mesh).readAll();
}

Material defaultGltfMaterial() {
    return gltfMaterial({}, 1.0, 1.0, {}, 1.0, "default");
}

}  // namespace umbra
