// glTF 2.0 materials (§3.9) as shading.md §8's inputs (README "Meshes"): the factors and
// texture references of the metallic-roughness model and the extensions umbra implements; the
// backends derive the Phong and §7 parameters from them at every hit. Each texture and image
// is checked and decoded once, when a material first uses it.
#include "scene/gltf_materials.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <utility>

#include "scene/gltf.h"
#include "scene/image_decode.h"
#include "scene/scene_files.h"

namespace umbra {
namespace {

float clamp01(double value) {
    return static_cast<float>(std::clamp(value, 0.0, 1.0));
}

// What a file loses when umbra ignores an extension it uses, for the warning.
const std::map<std::string, std::string> kIgnoredExtensionEffects = {
    {"KHR_materials_anisotropy", "highlights are not stretched"},
    {"KHR_materials_clearcoat", "no clearcoat layer"},
    {"KHR_materials_diffuse_transmission", "no diffuse transmission"},
    {"KHR_materials_dispersion", "no dispersion"},
    {"KHR_materials_iridescence", "no thin-film colours"},
    {"KHR_materials_pbrSpecularGlossiness",
     "the material's metallic-roughness values are used instead"},
    {"KHR_materials_sheen", "no sheen"},
    {"KHR_materials_specular", "the specular strength and colour are the metallic-roughness ones"},
    {"KHR_materials_variants", "every primitive keeps its default material"},
    {"KHR_texture_basisu", "KTX2 images are not read; a texture's PNG or JPEG source is used"},
    {"EXT_texture_webp", "WebP images are not read; a texture's PNG or JPEG source is used"},
    {"EXT_texture_avif", "AVIF images are not read; a texture's PNG or JPEG source is used"},
    {"KHR_draco_mesh_compression", "compressed data is not decoded; the plain accessors are read"},
    {"EXT_meshopt_compression",
     "compressed buffer views are not decoded; their fallbacks are read"},
    {"EXT_mesh_gpu_instancing", "each mesh is drawn once, without its instances"},
    {"KHR_animation_pointer", "its animation channels are not applied"},
    {"KHR_xmp_json_ld", "metadata, not drawn"},
};

// The extensions named anywhere a file may use them: extensionsUsed, and the extension
// objects of every top-level property (in case a file forgets to list one).
// Extensions nested in an extension's object (a texture reference of KHR_materials_transmission
// with its own KHR_texture_transform).
void addNestedExtensions(const tinygltf::Value& value, std::set<std::string>& names) {
    if (value.IsArray()) {
        for (int i = 0; i < static_cast<int>(value.ArrayLen()); ++i)
            addNestedExtensions(value.Get(i), names);
    }
    if (!value.IsObject()) return;
    for (const std::string& key : value.Keys()) {
        const tinygltf::Value& member = value.Get(key);
        if (key == "extensions" && member.IsObject()) {
            for (const std::string& name : member.Keys()) names.insert(name);
        }
        addNestedExtensions(member, names);
    }
}

std::set<std::string> usedExtensions(const tinygltf::Model& model) {
    std::set<std::string> names(model.extensionsUsed.begin(), model.extensionsUsed.end());
    const auto add = [&](const tinygltf::ExtensionMap& extensions) {
        for (const auto& [name, value] : extensions) {
            names.insert(name);
            addNestedExtensions(value, names);
        }
    };
    const auto addTexture = [&](const auto& info) { add(info.extensions); };
    add(model.extensions);
    for (const auto& m : model.materials) {
        add(m.extensions);
        add(m.pbrMetallicRoughness.extensions);
        addTexture(m.pbrMetallicRoughness.baseColorTexture);
        addTexture(m.pbrMetallicRoughness.metallicRoughnessTexture);
        addTexture(m.normalTexture);
        addTexture(m.occlusionTexture);
        addTexture(m.emissiveTexture);
    }
    for (const auto& t : model.textures) add(t.extensions);
    for (const auto& s : model.samplers) add(s.extensions);
    for (const auto& i : model.images) add(i.extensions);
    for (const auto& n : model.nodes) add(n.extensions);
    for (const auto& mesh : model.meshes) {
        add(mesh.extensions);
        for (const auto& p : mesh.primitives) add(p.extensions);
    }
    for (const auto& a : model.accessors) add(a.extensions);
    for (const auto& v : model.bufferViews) add(v.extensions);
    for (const auto& b : model.buffers) add(b.extensions);
    for (const auto& c : model.cameras) add(c.extensions);
    for (const auto& s : model.scenes) add(s.extensions);
    for (const auto& s : model.skins) add(s.extensions);
    for (const auto& a : model.animations) add(a.extensions);
    return names;
}

// A texture reference as written: glTF's textureInfo, or one inside a material extension.
struct TextureInfoText {
    int index = -1;
    int texCoord = 0;
    const tinygltf::Value* transform = nullptr;  // its KHR_texture_transform object
};

template <typename Info>
TextureInfoText textureInfoText(const Info& info) {
    TextureInfoText text{info.index, info.texCoord, nullptr};
    const auto it = info.extensions.find("KHR_texture_transform");
    if (it != info.extensions.end()) text.transform = &it->second;
    return text;
}

class MaterialReader {
public:
    MaterialReader(const tinygltf::Model& model, const std::string& fileName, const Warnings& warn,
                   const ImageFileReader& readImageFile, Mesh& mesh)
        : model(model), fileName(fileName), warn(warn), readImageFile(readImageFile), mesh(mesh) {}

    void readAll() {
        // One warning per extension that the file uses and umbra does not implement.
        for (const std::string& name : usedExtensions(model)) {
            if (implementsGltfExtension(name)) continue;
            const auto effect = kIgnoredExtensionEffects.find(name);
            warn(fileName + ": ignoring the glTF extension " + quotedText(name) + " (" +
                 (effect == kIgnoredExtensionEffects.end() ? std::string("not implemented")
                                                           : effect->second) +
                 ")");
        }
        for (std::size_t i = 0; i < model.materials.size(); ++i)
            mesh.materials.push_back(material(model.materials[i], i));
    }

private:
    [[noreturn]] void fail(const std::string& what) const { failInput(fileName, what); }

    // A material extension's object, or nullptr.
    static const tinygltf::Value* extension(const tinygltf::Material& m, const char* name) {
        const auto it = m.extensions.find(name);
        return it == m.extensions.end() ? nullptr : &it->second;
    }

    // The finite number `key` of an extension object, else `fallback`; a value that is not a
    // number is an error.
    double number(const tinygltf::Value* object, const char* key, double fallback,
                  const std::string& where) const {
        if (object == nullptr || !object->IsObject() || !object->Has(key)) return fallback;
        const tinygltf::Value& value = object->Get(key);
        if (!value.IsNumber() || !std::isfinite(value.GetNumberAsDouble()))
            fail(where + "." + key + " must be a number");
        return value.GetNumberAsDouble();
    }

    // A texture reference inside an extension object (KHR_materials_transmission's), or none.
    TextureInfoText extensionTexture(const tinygltf::Value* object, const char* key,
                                     const std::string& where) const {
        if (object == nullptr || !object->IsObject() || !object->Has(key)) return {};
        const tinygltf::Value& info = object->Get(key);
        const std::string name = where + "." + key;
        if (!info.IsObject() || !info.Has("index") || !info.Get("index").IsNumber())
            fail(name + " must be a texture reference with an index");
        TextureInfoText text;
        text.index = info.Get("index").GetNumberAsInt();
        if (info.Has("texCoord")) {
            if (!info.Get("texCoord").IsNumber()) fail(name + ".texCoord must be a number");
            text.texCoord = info.Get("texCoord").GetNumberAsInt();
        }
        if (info.Has("extensions") && info.Get("extensions").IsObject()) {
            const tinygltf::Value& extensions = info.Get("extensions");
            if (extensions.Has("KHR_texture_transform"))
                text.transform = &extensions.Get("KHR_texture_transform");
        }
        return text;
    }

    Material material(const tinygltf::Material& m, std::size_t index) {
        const std::string name = "material " + quotedText(m.name);
        const std::string where = "materials[" + std::to_string(index) + "]";
        const auto& pbr = m.pbrMetallicRoughness;
        Material material;
        material.name = m.name;
        // shading.md §8: the factors, clamped to glTF's ranges; the backends derive the rest.
        material.diffuse = vec3(clamp01(numberOr(pbr.baseColorFactor, 0, 1.0)),
                                clamp01(numberOr(pbr.baseColorFactor, 1, 1.0)),
                                clamp01(numberOr(pbr.baseColorFactor, 2, 1.0)));
        material.alpha = clamp01(numberOr(pbr.baseColorFactor, 3, 1.0));
        MetallicRoughness factors;
        factors.metallic = clamp01(std::isfinite(pbr.metallicFactor) ? pbr.metallicFactor : 1.0);
        factors.roughness = clamp01(std::isfinite(pbr.roughnessFactor) ? pbr.roughnessFactor : 1.0);
        material.model = ShadingModel::Blinn;
        material.fresnel = true;

        const tinygltf::Value* strength = extension(m, "KHR_materials_emissive_strength");
        double emissiveStrength = number(strength, "emissiveStrength", 1.0,
                                         where + ".extensions.KHR_materials_emissive_strength");
        if (emissiveStrength < 0.0) emissiveStrength = 1.0;
        material.emissive =
            vec3(static_cast<float>(std::max(0.0, numberOr(m.emissiveFactor, 0, 0.0)) *
                                    emissiveStrength),
                 static_cast<float>(std::max(0.0, numberOr(m.emissiveFactor, 1, 0.0)) *
                                    emissiveStrength),
                 static_cast<float>(std::max(0.0, numberOr(m.emissiveFactor, 2, 0.0)) *
                                    emissiveStrength));

        material.diffuseTexture =
            texture(textureInfoText(pbr.baseColorTexture), name + " baseColorTexture");
        material.emissiveTexture =
            texture(textureInfoText(m.emissiveTexture), name + " emissiveTexture");
        material.metallicRoughnessTexture = texture(textureInfoText(pbr.metallicRoughnessTexture),
                                                    name + " metallicRoughnessTexture");
        material.normalTexture = texture(textureInfoText(m.normalTexture), name + " normalTexture");
        material.normalScale =
            std::isfinite(m.normalTexture.scale) ? static_cast<float>(m.normalTexture.scale) : 1.0f;
        material.occlusionTexture =
            texture(textureInfoText(m.occlusionTexture), name + " occlusionTexture");
        material.occlusionStrength =
            clamp01(std::isfinite(m.occlusionTexture.strength) ? m.occlusionTexture.strength : 1.0);

        // KHR_materials_transmission: the factor times the texture's red channel.
        const tinygltf::Value* transmission = extension(m, "KHR_materials_transmission");
        const std::string transmissionWhere = where + ".extensions.KHR_materials_transmission";
        factors.transmission =
            clamp01(number(transmission, "transmissionFactor", 0.0, transmissionWhere));
        material.transmissionTexture =
            texture(extensionTexture(transmission, "transmissionTexture", transmissionWhere),
                    name + " transmissionTexture");
        material.metallicRoughness = factors;

        // KHR_materials_ior: 0 is glTF's specular-glossiness compatibility mode (an infinite
        // index whose Fresnel term is 1), which §8 has no place for: the default 1.5, warned.
        const tinygltf::Value* ior = extension(m, "KHR_materials_ior");
        const double iorValue = number(ior, "ior", 1.5, where + ".extensions.KHR_materials_ior");
        if (iorValue == 0.0) {
            if (!warnedIorZero) {
                warn(fileName + ": " + name +
                     " has KHR_materials_ior ior 0 (specular-glossiness compatibility), which " +
                     "umbra does not implement: it uses ior 1.5, and so does any other such "
                     "material");
            }
            warnedIorZero = true;
        } else if (!(iorValue > 0.0) || iorValue > std::numeric_limits<float>::max()) {
            // glTF asks for >= 1; umbra's own rule (scene-format.md) is > 0, which §7 handles.
            fail(where + ".extensions.KHR_materials_ior.ior must be 0 or a positive float");
        } else {
            material.ior = static_cast<float>(iorValue);
        }

        // KHR_materials_volume: only whether a transmissive surface bounds a volume (glTF: a
        // transmissive material without one is thin-walled). Attenuation is not implemented.
        const tinygltf::Value* volume = extension(m, "KHR_materials_volume");
        const std::string volumeWhere = where + ".extensions.KHR_materials_volume";
        const double thickness = number(volume, "thicknessFactor", 0.0, volumeWhere);
        if (transmission != nullptr) material.thin = !(thickness > 0.0);
        if (volume != nullptr && volume->IsObject() && !warnedAttenuation) {
            const double distance =
                volume->Has("attenuationDistance") && volume->Get("attenuationDistance").IsNumber()
                    ? volume->Get("attenuationDistance").GetNumberAsDouble()
                    : INFINITY;
            bool coloured = false;
            if (volume->Has("attenuationColor") && volume->Get("attenuationColor").IsArray()) {
                const tinygltf::Value& colour = volume->Get("attenuationColor");
                for (int c = 0; c < static_cast<int>(colour.ArrayLen()); ++c) {
                    if (colour.Get(c).IsNumber() && colour.Get(c).GetNumberAsDouble() != 1.0)
                        coloured = true;
                }
            }
            if (std::isfinite(distance) || coloured) {
                warn(fileName + ": ignoring KHR_materials_volume attenuationDistance and " +
                     "attenuationColor (no absorption inside volumes)");
                warnedAttenuation = true;
            }
        }

        material.unlit = extension(m, "KHR_materials_unlit") != nullptr;

        // glTF's alpha and sides (defaults OPAQUE, 0.5, single-sided).
        if (m.alphaMode == "OPAQUE" || m.alphaMode.empty()) {
            material.alphaMode = AlphaMode::Opaque;
        } else if (m.alphaMode == "MASK") {
            material.alphaMode = AlphaMode::Mask;
        } else if (m.alphaMode == "BLEND") {
            material.alphaMode = AlphaMode::Blend;
        } else {
            fail(where + ".alphaMode " + quotedText(m.alphaMode) + " is not OPAQUE, MASK or BLEND");
        }
        material.alphaCutoff = clamp01(std::isfinite(m.alphaCutoff) ? m.alphaCutoff : 0.5);
        material.doubleSided = m.doubleSided;

        return material;
    }

    // KHR_texture_transform of a texture reference: offset, rotation, scale, and the
    // coordinate set it overrides with (shading.md §3a).
    TextureTransform transform(const tinygltf::Value& object, const std::string& name,
                               int& texCoord) const {
        const std::string where = name + " KHR_texture_transform";
        if (!object.IsObject()) fail(where + " must be an object");
        TextureTransform t;
        const auto pair = [&](const char* key, vec2 fallback) {
            if (!object.Has(key)) return fallback;
            const tinygltf::Value& value = object.Get(key);
            if (!value.IsArray() || value.ArrayLen() != 2 || !value.Get(0).IsNumber() ||
                !value.Get(1).IsNumber()) {
                fail(where + " " + key + " must be 2 numbers");
            }
            const vec2 v(static_cast<float>(value.Get(0).GetNumberAsDouble()),
                         static_cast<float>(value.Get(1).GetNumberAsDouble()));
            if (!std::isfinite(v.x) || !std::isfinite(v.y))
                fail(where + " " + key + " is beyond float range");
            return v;
        };
        t.offset = pair("offset", t.offset);
        t.scale = pair("scale", t.scale);
        if (object.Has("rotation")) {
            const tinygltf::Value& value = object.Get("rotation");
            if (!value.IsNumber() || !std::isfinite(value.GetNumberAsDouble()))
                fail(where + " rotation must be a number");
            t.rotation = static_cast<float>(value.GetNumberAsDouble());
        }
        if (object.Has("texCoord")) {
            if (!object.Get("texCoord").IsNumber()) fail(where + " texCoord must be a number");
            texCoord = object.Get("texCoord").GetNumberAsInt();
        }
        return t;
    }

    // A material's texture: its index in mesh.textures (-1: none), texture coordinate set and
    // transform. Each image is decoded once, when a material first uses it.
    TextureReference texture(const TextureInfoText& info, const std::string& name) {
        if (info.index < 0) return {};
        if (static_cast<std::size_t>(info.index) >= model.textures.size()) {
            fail(name + " names texture " + std::to_string(info.index) + ", but the file has " +
                 std::to_string(model.textures.size()));
        }
        int texCoord = info.texCoord;
        TextureTransform textureTransform;
        if (info.transform != nullptr)
            textureTransform = transform(*info.transform, name, texCoord);
        if (texCoord < 0 || texCoord >= kTexCoordSets) {
            warn(fileName + ": " + name + " reads TEXCOORD_" + std::to_string(texCoord) +
                 "; umbra reads TEXCOORD_0 and TEXCOORD_1 only, so it is ignored");
            return {};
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
                // shading.md §3a: magFilter only; minFilter's mipmaps are not made.
                texture.filter = sampler.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST
                                     ? Filter::Nearest
                                     : Filter::Linear;
            }
            textureSlots[key] = static_cast<int>(mesh.textures.size());
            mesh.textures.push_back(texture);
        }
        return {textureSlots[key], texCoord, textureTransform};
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
    bool warnedSourceless = false;
    bool warnedIorZero = false;
    bool warnedAttenuation = false;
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
    // glTF 2.0 §3.9.6: base colour 1, metallic 1, roughness 1, opaque, single-sided.
    Material material;
    material.name = "default";
    material.diffuse = vec3(1.0f);
    material.alpha = 1.0f;
    material.metallicRoughness = MetallicRoughness{1.0f, 1.0f, 0.0f};
    material.model = ShadingModel::Blinn;
    material.fresnel = true;
    material.doubleSided = false;
    return material;
}

}  // namespace umbra
