#pragma once
// PackedScene: the flat arrays that the GPU reads, built once from a Scene (DESIGN.md).
// Both backends render from it, so the CPU reference exercises packing too.
#include <cstdint>
#include <vector>

#include "bvh/bvh.h"
#include "scene/scene.h"
#include "shaders/layout.h"

namespace umbra {

struct PackedScene {
    gpu::SceneUniforms uniforms{};
    std::vector<gpu::Sphere> spheres;
    std::vector<gpu::Plane> planes;
    std::vector<gpu::Triangle> triangles;
    std::vector<gpu::TriangleAttributes> triangleAttributes;
    // Beside triangleAttributes when some triangle has glTF tangents, else empty.
    std::vector<gpu::TriangleTangents> triangleTangents;
    std::vector<gpu::Material> materials;
    std::vector<gpu::Texture> textures;
    std::vector<std::uint32_t> texels;  // the sRGB table, then every image, RGBA8 with red in
                                        // the lowest byte (layout.h kSrgbTableTexels)
    std::vector<gpu::Light> lights;
    std::vector<gpu::BvhNode> bvhNodes;     // over the spheres and triangles
    std::vector<std::int32_t> bvhPrimitives;  // primitive ids in leaf order
    BvhStats bvhStats;
    // What the scene holds, the layout.h kScene* bits: what a backend may specialize on.
    int features = gpu::kSceneFeaturesAll;

    int width() const { return uniforms.image.x; }
    int height() const { return uniforms.image.y; }
};

// Flattens a valid Scene (as the loaders produce it) and builds its BVH; the triangles are
// stored in the BVH's leaf order, which is the order their primitive ids count.
// uniforms.options is left to the backend, which fills it from its RenderSettings.
// Throws InputError when there are more primitives or texels than ids and offsets reach.
PackedScene pack(const Scene& scene);

}  // namespace umbra
