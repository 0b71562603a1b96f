// What the seeded random scenes of test_parity.cpp cover (README "Tests"): each feature of
// the v1 and v2 scene in some of the 60 seeds, on primitives that use it.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "random_scene.h"

namespace umbra {
namespace {

constexpr std::uint32_t kSeeds = 60;  // test_parity.cpp's Range(1, 61)

// The materials that some primitive uses.
std::vector<Material> usedMaterials(const Scene& scene) {
    std::vector<bool> used(scene.materials.size(), false);
    for (const Sphere& s : scene.spheres) used[s.material] = true;
    for (const Plane& p : scene.planes) used[p.material] = true;
    for (const Triangle& t : scene.triangles) used[t.material] = true;
    std::vector<Material> materials;
    for (std::size_t i = 0; i < used.size(); ++i)
        if (used[i]) materials.push_back(scene.materials[i]);
    return materials;
}

bool anyMaterial(const Scene& scene, const std::function<bool(const Material&)>& has) {
    for (const Material& m : usedMaterials(scene))
        if (has(m)) return true;
    return false;
}

bool reflects(const Material& m) {
    return m.reflective && *m.reflective != vec3(0.0f);
}

bool transmits(const Material& m) {
    return m.transmissive != vec3(0.0f);
}

// What lets a shadow ray's light through (shading.md §4, pack.cpp's kSurfaceTranslucent).
bool translucent(const Material& m) {
    return m.alphaMode == AlphaMode::Blend || transmits(m);
}

// Whether some plane's material is `that`.
bool anyPlane(const Scene& scene, const std::function<bool(const Material&)>& that) {
    for (const Plane& plane : scene.planes)
        if (that(scene.materials[plane.material])) return true;
    return false;
}

// Whether some single-sided triangle turns its front (or its back) to the camera.
bool singleSidedFacing(const Scene& scene, bool front) {
    const Camera& camera = scene.camera;
    for (const Triangle& t : scene.triangles) {
        if (scene.materials[t.material].doubleSided) continue;
        const vec3 face = glm::cross(t.vertices[1] - t.vertices[0], t.vertices[2] - t.vertices[0]);
        const vec3 view = camera.projection == Projection::Orthographic
                              ? camera.target - camera.position
                              : t.vertices[0] - camera.position;
        if ((glm::dot(face, view) < 0.0f) == front) return true;
    }
    return false;
}

bool isVersion1(const Scene& scene) {
    const Material plain;
    for (const Material& m : scene.materials) {
        if (m.reflective || transmits(m) || m.fresnel || m.alphaMode != plain.alphaMode ||
            m.doubleSided != plain.doubleSided || m.unlit)
            return false;
    }
    for (const Triangle& t : scene.triangles)
        if (t.alphas) return false;
    const Scene defaults;
    return scene.maxDepth == defaults.maxDepth && scene.exposure == defaults.exposure &&
           scene.toneMap == defaults.toneMap;
}

struct Feature {
    std::string name;
    std::function<bool(const Scene&)> in;
};

std::vector<Feature> features() {
    std::vector<Feature> list = {
        // v1
        {"a plane", [](const Scene& s) { return !s.planes.empty(); }},
        {"a triangle with vertex normals",
         [](const Scene& s) {
             for (const Triangle& t : s.triangles)
                 if (t.normals) return true;
             return false;
         }},
        {"an orthographic camera",
         [](const Scene& s) { return s.camera.projection == Projection::Orthographic; }},
        {"the camera inside a sphere",
         [](const Scene& s) {
             for (const Sphere& sphere : s.spheres)
                 if (glm::length(s.camera.position - sphere.center) < sphere.radius) return true;
             return false;
         }},
        {"supersampling", [](const Scene& s) { return s.samples > 1; }},
        {"a Blinn material",
         [](const Scene& s) {
             return anyMaterial(s,
                                [](const Material& m) { return m.model == ShadingModel::Blinn; });
         }},
        // The shader is specialized on the models present (kScenePhongMaterials,
        // kSceneBlinnMaterials): scenes with one of them alone compile the other out.
        {"Blinn materials only (glTF ones shade as Blinn)",
         [](const Scene& s) {
             return !anyMaterial(s, [](const Material& m) {
                 return m.model != ShadingModel::Blinn && !m.metallicRoughness;
             });
         }},
        {"Phong materials only",
         [](const Scene& s) {
             return !anyMaterial(s, [](const Material& m) {
                 return m.model == ShadingModel::Blinn || m.metallicRoughness;
             });
         }},
        {"a light with a range",
         [](const Scene& s) {
             for (const Light& light : s.lights)
                 if (light.range) return true;
             return false;
         }},
        {"a v1 scene", isVersion1},
        // v2 materials
        {"reflection without Fresnel",
         [](const Scene& s) {
             return anyMaterial(s, [](const Material& m) { return reflects(m) && !m.fresnel; });
         }},
        {"Fresnel with reflective given",
         [](const Scene& s) {
             return anyMaterial(s, [](const Material& m) { return m.fresnel && m.reflective; });
         }},
        {"Fresnel with F0 from ior",
         [](const Scene& s) {
             return anyMaterial(s, [](const Material& m) { return m.fresnel && !m.reflective; });
         }},
        {"refraction",
         [](const Scene& s) {
             return anyMaterial(s, [](const Material& m) { return transmits(m) && !m.thin; });
         }},
        {"thin transmission",
         [](const Scene& s) {
             return anyMaterial(s, [](const Material& m) { return transmits(m) && m.thin; });
         }},
        {"reflection and transmission together",
         [](const Scene& s) {
             return anyMaterial(s, [](const Material& m) { return reflects(m) && transmits(m); });
         }},
        {"a masked material",
         [](const Scene& s) {
             return anyMaterial(s,
                                [](const Material& m) { return m.alphaMode == AlphaMode::Mask; });
         }},
        {"a blended material",
         [](const Scene& s) {
             return anyMaterial(s,
                                [](const Material& m) { return m.alphaMode == AlphaMode::Blend; });
         }},
        {"an unlit material",
         [](const Scene& s) { return anyMaterial(s, [](const Material& m) { return m.unlit; }); }},
        {"a single-sided triangle seen from the front",
         [](const Scene& s) { return singleSidedFacing(s, true); }},
        {"a single-sided triangle seen from the back",
         [](const Scene& s) { return singleSidedFacing(s, false); }},
        {"vertex alphas on a masked triangle",
         [](const Scene& s) {
             for (const Triangle& t : s.triangles)
                 if (t.alphas && s.materials[t.material].alphaMode == AlphaMode::Mask) return true;
             return false;
         }},
        {"a masked triangle that its cutoff crosses",
         [](const Scene& s) {
             for (const Triangle& t : s.triangles) {
                 const Material& m = s.materials[t.material];
                 if (!t.alphas || m.alphaMode != AlphaMode::Mask) continue;
                 const auto [low, high] = std::minmax_element(t.alphas->begin(), t.alphas->end());
                 if (m.alpha * *low < m.alphaCutoff && m.alpha * *high > m.alphaCutoff) return true;
             }
             return false;
         }},
        // The shader leaves out the tests that no plane needs (kSceneMaskedPlanes,
        // kSceneTranslucentPlanes), however the BVH's primitives need theirs.
        // (A masked plane that its cutoff removes: Coverage.MaskedPlaneInFrontOfAnOpaqueTriangle.)
        {"a masked plane",
         [](const Scene& s) {
             return anyPlane(s, [](const Material& m) { return m.alphaMode == AlphaMode::Mask; });
         }},
        {"a translucent plane",
         [](const Scene& s) { return anyPlane(s, translucent); }},
        {"opaque planes beside a masked or translucent sphere or triangle",
         [](const Scene& s) {
             const auto tested = [](const Material& m) {
                 return m.alphaMode == AlphaMode::Mask || translucent(m);
             };
             if (s.planes.empty() || anyPlane(s, tested)) return false;
             for (const Sphere& sphere : s.spheres)
                 if (tested(s.materials[sphere.material])) return true;
             for (const Triangle& t : s.triangles)
                 if (tested(s.materials[t.material])) return true;
             return false;
         }},
        {"vertex alphas on a blended triangle",
         [](const Scene& s) {
             for (const Triangle& t : s.triangles)
                 if (t.alphas && s.materials[t.material].alphaMode == AlphaMode::Blend) return true;
             return false;
         }},
        // v2 settings
        {"maxDepth 0", [](const Scene& s) { return s.maxDepth == 0; }},
        {"maxDepth 8", [](const Scene& s) { return s.maxDepth == kMaxDepth; }},
        {"a negative exposure", [](const Scene& s) { return s.exposure < 0.0f; }},
        {"a positive exposure", [](const Scene& s) { return s.exposure > 0.0f; }},
    };
    for (const auto& [toneMap, name] :
         {std::pair{ToneMap::Clamp, "clamp"}, std::pair{ToneMap::None, "none"},
          std::pair{ToneMap::Reinhard, "reinhard"}, std::pair{ToneMap::Aces, "aces"},
          std::pair{ToneMap::PbrNeutral, "pbrNeutral"}}) {
        list.push_back({std::string("toneMap ") + name,
                        [toneMap](const Scene& s) { return s.toneMap == toneMap; }});
    }
    for (const auto& [type, name] :
         {std::pair{LightType::Point, "a point light"}, std::pair{LightType::Spot, "a spot light"},
          std::pair{LightType::Directional, "a directional light"}}) {
        list.push_back({name, [type](const Scene& s) {
                            for (const Light& light : s.lights)
                                if (light.type == type) return true;
                            return false;
                        }});
    }
    return list;
}

TEST(RandomParityScenes, CoverEveryPrimitiveMaterialOptionLightAndSetting) {
    std::vector<Scene> scenes;
    for (std::uint32_t seed = 1; seed <= kSeeds; ++seed) scenes.push_back(test::randomScene(seed));
    for (const Feature& feature : features()) {
        int seeds = 0;
        for (const Scene& scene : scenes) seeds += feature.in(scene) ? 1 : 0;
        EXPECT_GT(seeds, 0) << "no random parity scene has " << feature.name;
    }
}

}  // namespace
}  // namespace umbra
