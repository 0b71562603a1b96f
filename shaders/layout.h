// The GPU data layout, defined once (DESIGN.md): included by the shaders (GLSL) and by
// host/pack (C++). Only vec4 / ivec4 / uvec4 members, so std140 and std430 agree and C++
// needs no padding rules; host/pack/pack.cpp pins every size and offset with static_assert.
#ifndef UMBRA_LAYOUT_H
#define UMBRA_LAYOUT_H

#ifdef __cplusplus
#include <glm/vec4.hpp>
namespace umbra::gpu {
using vec4 = glm::vec4;
using ivec4 = glm::ivec4;
using uvec4 = glm::uvec4;
#define UMBRA_CONST inline constexpr
#define UMBRA_CACHE_LINE alignas(64)  // a BVH node is one cache line of the CPU's
#else
#define UMBRA_CONST const
#define UMBRA_CACHE_LINE
#endif

// Descriptor bindings of set 0. The scene's arrays (1-5, 7-11) are read-only uniform texel
// buffers of 32-bit words: an array of structs in RGBA32UI, one texel per vec4 slot (each
// struct below is k...Words slots), an array of 32-bit values in R32UI. raytrace.comp
// reads them back into the structs, floats by uintBitsToFloat, so every bit is kept.
UMBRA_CONST int kBindingScene = 0;  // uniform buffer: SceneUniforms
UMBRA_CONST int kBindingSpheres = 1;
UMBRA_CONST int kBindingPlanes = 2;
UMBRA_CONST int kBindingTriangles = 3;
UMBRA_CONST int kBindingMaterials = 4;
UMBRA_CONST int kBindingLights = 5;
UMBRA_CONST int kBindingImage = 6;  // storage buffer: vec4 per pixel, row 0 at the top
UMBRA_CONST int kBindingBvhNodes = 7;
UMBRA_CONST int kBindingBvhPrimitives = 8;
UMBRA_CONST int kBindingTriangleAttributes = 9;
UMBRA_CONST int kBindingTextures = 10;
UMBRA_CONST int kBindingTexels = 11;  // uint per texel: RGBA8, red in the lowest byte
UMBRA_CONST int kBindingRayCounter = 12;  // storage buffer: RayCounter

// The traversal stack of bvh.glsl / bvh.cpp; the builder keeps every tree shallower.
UMBRA_CONST int kBvhStackSize = 64;

UMBRA_CONST int kProjectionPerspective = 0;
UMBRA_CONST int kProjectionOrthographic = 1;

UMBRA_CONST int kLightPoint = 0;
UMBRA_CONST int kLightSpot = 1;
UMBRA_CONST int kLightDirectional = 2;

UMBRA_CONST int kModelPhong = 0;
UMBRA_CONST int kModelBlinn = 1;

// shading.md §3a: how a texture axis treats coordinates outside [0, 1].
UMBRA_CONST int kWrapRepeat = 0;
UMBRA_CONST int kWrapClamp = 1;
UMBRA_CONST int kWrapMirror = 2;

UMBRA_CONST int kNoTexture = -1;     // Material.textures.x, .z
UMBRA_CONST int kNoAttributes = -1;  // Triangle.info.z

// Debug outputs (cli.md --aov); kAovNone is the lit colour.
UMBRA_CONST int kAovNone = 0;
UMBRA_CONST int kAovDepth = 1;
UMBRA_CONST int kAovNormal = 2;
UMBRA_CONST int kAovPrimitive = 3;
UMBRA_CONST int kAovShadow = 4;

// Primitive ids number the spheres first, then the planes, then the triangles, each in
// PackedScene order; -1 is no hit.
UMBRA_CONST int kNoPrimitive = -1;

// Camera, image and scene-wide settings. The camera basis is shading.md §1's forward,
// right, up' (computed once on the host).
struct SceneUniforms {
    vec4 cameraPosition;  // xyz = C, w = h (tan(fov/2), or orthoHeight/2)
    vec4 cameraRight;     // xyz = right
    vec4 cameraUp;        // xyz = up'
    vec4 cameraForward;   // xyz = forward
    vec4 background;      // xyz
    vec4 ambient;         // xyz = A_L, w = shadowBias
    ivec4 image;          // x = width, y = height, z = samples per axis n, w = projection
    ivec4 counts;         // x = spheres, y = planes, z = triangles, w = lights
    ivec4 options;        // x = aov (set by the backend from its RenderSettings)
    ivec4 bvh;            // x = BVH node count (0: no spheres or triangles)
    // shading.md §3a: the linear value of each 8-bit sRGB code c, at [c / 4][c % 4]. One
    // table that both backends read, so their texels decode identically.
    vec4 srgbToLinear[64];
};

// Push constants of one dispatch. The image is rendered in tiles (DESIGN.md "Vulkan"), into
// a buffer that holds a band of rows [z, w) (so that no buffer exceeds
// maxStorageBufferRange); pixel (x, y) is element (y - z) * width + x of the band.
struct TileConstants {
    ivec4 origin;  // xy = the tile's first pixel, z = the band's first row, w = its end row
};

struct Sphere {
    vec4 centerRadius;  // xyz = centre S, w = radius r
    ivec4 info;         // x = material
};
UMBRA_CONST int kSphereWords = 2;

struct Plane {
    vec4 point;   // xyz = Q
    vec4 normal;  // xyz = n, as given (any non-zero length)
    ivec4 info;   // x = material
};
UMBRA_CONST int kPlaneWords = 3;

struct Triangle {
    vec4 vertex0;  // xyz, counter-clockwise seen from the front
    vec4 vertex1;
    vec4 vertex2;
    vec4 normal0;  // xyz vertex normals, when info.y == 1
    vec4 normal1;
    vec4 normal2;
    ivec4 info;    // x = material, y = 1 if it has vertex normals, z = its attributes
                   // (index into the TriangleAttributes, or kNoAttributes)
};
UMBRA_CONST int kTriangleWords = 7;

// What only some triangles carry (shading.md §3a), kept apart so that plain meshes do not
// pay for it: per corner the texture coordinates of sets 0 and 1 and the vertex colour.
struct TriangleAttributes {
    vec4 texcoords0;  // corner 0: xy = set 0, zw = set 1 ((0, 0) where absent)
    vec4 texcoords1;
    vec4 texcoords2;
    vec4 color0;      // corner 0: xyz = linear RGB (white where absent)
    vec4 color1;
    vec4 color2;
};
UMBRA_CONST int kTriangleAttributesWords = 6;

struct Material {
    vec4 ambient;   // xyz = A_M
    vec4 diffuse;   // xyz = D_M
    vec4 specular;  // xyz = S_M, w = shininess
    vec4 emissive;  // xyz = E_M
    ivec4 info;     // x = model (kModelPhong, kModelBlinn)
    ivec4 textures; // x = diffuse texture (index, or kNoTexture), y = its coordinate set,
                    // z = emissive texture, w = its coordinate set
};
UMBRA_CONST int kMaterialWords = 6;

// A texture: an image in the texel buffer and its wrap modes.
struct Texture {
    ivec4 image;  // x = width, y = height, z = its first texel in the texel buffer
    ivec4 wrap;   // x = along u (kWrapRepeat, kWrapClamp, kWrapMirror), y = along v
};
UMBRA_CONST int kTextureWords = 2;

struct Light {
    vec4 position;     // xyz = L_P (point, spot)
    vec4 direction;    // xyz = unit direction the light points (spot, directional)
    vec4 diffuse;      // xyz = D_L
    vec4 specular;     // xyz = S_L
    vec4 attenuation;  // xyz = kc, kl, kq; w = range, 0 for none
    vec4 cone;         // x = cos(innerAngle), y = cos(outerAngle) (spot)
    ivec4 info;        // x = type (kLightPoint, kLightSpot, kLightDirectional)
};
UMBRA_CONST int kLightWords = 7;

// An inner node of the BVH over the spheres and triangles (planes are unbounded and stay
// outside), holding the boxes of its two children, so that one fetch tests both; node 0 is
// the root, and nodes are in depth-first order. The boxes are stored axis by axis, and the
// integers apart from the floats (a NaN bit pattern need not survive a float register).
// Of child c: its link is an inner child's node index, or a leaf's first entry in the BVH
// primitive list; its count is kBvhInnerChild for an inner child, else the leaf's primitive
// count (0 for the empty second child that the root of a one-leaf tree has).
struct UMBRA_CACHE_LINE BvhNode {
    vec4 x;          // child 0's box spans [x, y] along x, child 1's [z, w]
    vec4 y;          // along y likewise
    vec4 z;          // along z likewise
    ivec4 children;  // x = child 0's link, y = its count; z, w = child 1's
};
UMBRA_CONST int kBvhNodeWords = 4;
UMBRA_CONST int kBvhInnerChild = -1;
// A leaf holds at most this many primitives: the traversals' stacks keep a leaf's count in
// 4 bits (bvh.glsl childReference).
UMBRA_CONST int kBvhMaxLeafSize = 8;

// The rays a render traced (cli.md `umbra bench`): every closestHit and occluded query is
// one. A 64-bit count in two words, x = low, y = high, because 64-bit atomics are optional
// in Vulkan; the backend zeroes it before the first tile.
struct RayCounter {
    uvec4 rays;
};

// The BVH primitive list (binding kBindingBvhPrimitives) holds primitive ids (above): the
// leaves' primitives, leaf after leaf. Triangles are stored in the order they appear there.

#ifdef __cplusplus
}  // namespace umbra::gpu
#endif
#undef UMBRA_CONST
#undef UMBRA_CACHE_LINE
#endif
