// The GPU data layout, defined once (DESIGN.md): included by the shaders (GLSL) and by
// host/pack and host/reference (C++). Only vec4 / ivec4 / uvec4 members, so std140 and
// std430 agree and C++ needs no padding rules; a static_assert beside each struct pins every
// size and offset. Constants that both backends use are defined here, once.
#ifndef UMBRA_LAYOUT_H
#define UMBRA_LAYOUT_H

#ifdef __cplusplus
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

#include <glm/vec4.hpp>
namespace umbra::gpu {
using uint = std::uint32_t;
using vec4 = glm::vec4;
using ivec4 = glm::ivec4;
using uvec4 = glm::uvec4;
#define UMBRA_CONST inline constexpr
#define UMBRA_CACHE_LINE alignas(64)  // a BVH node is one cache line of the CPU's
#else
#define UMBRA_CONST const
#define UMBRA_CACHE_LINE
#endif

// Descriptor bindings of set 0. The scene's arrays (1-5, 7-11, 13) are read-only uniform texel
// buffers of 32-bit words: an array of structs in RGBA32UI, one texel per vec4 slot (each
// struct below is k...Words slots), an array of 32-bit values in R32UI. raytrace.comp
// reads them back into the structs, floats by uintBitsToFloat, so every bit is kept.
// SceneUniforms is a read-only storage buffer, not a uniform buffer: lavapipe (Mesa 22.3)
// inlines a uniform buffer's branch-deciding values into the shader and compiles it again
// at every dispatch (README "The GPU backend").
UMBRA_CONST int kBindingScene = 0;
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
UMBRA_CONST int kBindingTexels = 11;  // uint per texel: RGBA8, red in the lowest byte; first
                                      // the sRGB table (kSrgbTableTexels)
UMBRA_CONST int kBindingRayCounter = 12;  // storage buffer: RayCounter
UMBRA_CONST int kBindingTriangleTangents = 13;

// The traversal stack of bvh.glsl / bvh.cpp; the builder refuses a tree that may need more
// (BvhStats::stackNeed: up to three entries per level of the 4-wide tree; tests/unit/
// test_bvh.cpp's pathological spacing needs 79, bumpy-1m 45).
UMBRA_CONST int kBvhStackSize = 96;

UMBRA_CONST int kProjectionPerspective = 0;
UMBRA_CONST int kProjectionOrthographic = 1;

UMBRA_CONST int kLightPoint = 0;
UMBRA_CONST int kLightSpot = 1;
UMBRA_CONST int kLightDirectional = 2;

UMBRA_CONST int kModelPhong = 0;
UMBRA_CONST int kModelBlinn = 1;

// shading.md §2a: Material.info.y.
UMBRA_CONST int kAlphaOpaque = 0;
UMBRA_CONST int kAlphaMask = 1;
UMBRA_CONST int kAlphaBlend = 2;

// Material.info.z, bits.
UMBRA_CONST int kMaterialThin = 1;     // §7: transmits without bending
UMBRA_CONST int kMaterialFresnel = 2;  // §7: Schlick-weighted reflection and transmission
UMBRA_CONST int kMaterialUnlit = 4;    // §3: lit = D_M
// §8: a glTF metallic-roughness material, whose Phong and §7 terms are derived at each hit
// (Material.metallicRoughness).
UMBRA_CONST int kMaterialMetallicRoughness = 8;

// Triangle.info.y, bits.
UMBRA_CONST int kTriangleVertexNormals = 1;  // normal0-2 hold its vertex normals
UMBRA_CONST int kTriangleTangents = 2;       // its TriangleTangents hold glTF TANGENTs (§3b)
UMBRA_CONST int kTriangleNormalMapped = 4;   // its material has a normal map (§3b)

// What a candidate intersection with a primitive must be tested for before it counts (§2a,
// §4), from its material: Sphere.info.y, Plane.info.y, Triangle.info.w, bits. A primitive
// with none counts wherever it is hit and blocks every shadow ray, as in v1; the scene's
// union of them (SceneUniforms.tracing.z) lets the shader leave out the tests no primitive
// needs.
UMBRA_CONST int kSurfaceSingleSided = 1;  // a triangle not hit from the back
UMBRA_CONST int kSurfaceMasked = 2;       // alphaMode mask: not hit where α < alphaCutoff
UMBRA_CONST int kSurfaceTranslucent = 4;  // blend or transmissive: lets light through (§4)
UMBRA_CONST int kSurfaceTestsAll = 7;

// What a scene contains (PackedScene::features, bits): the GPU backend specializes its shader
// on them (raytrace.comp sceneFeatures), because lavapipe runs every path of an `if` whether
// or not a lane takes it, so a scene should carry only the paths it can take. The CPU
// reference branches for real and reads none of them: the parity tests then also check that
// a scene's features leave out nothing it needs.
UMBRA_CONST int kSceneSpheres = 1;
UMBRA_CONST int kScenePlanes = 2;
UMBRA_CONST int kSceneTriangles = 4;
UMBRA_CONST int kSceneTriangleAttributes = 8;  // some triangle has texcoords or colours (§3a)
UMBRA_CONST int kSceneNormalMaps = 16;         // some triangle is kTriangleNormalMapped (§3b)
UMBRA_CONST int kSceneMetallicRoughness = 32;  // some material is (§8)
UMBRA_CONST int kSceneBaseColorTextures = 64;  // Material.textures.x
UMBRA_CONST int kSceneEmissiveTextures = 128;  // Material.textures.y
UMBRA_CONST int kSceneOcclusionTextures = 256;  // Material.textures.w
UMBRA_CONST int kSceneMetallicRoughnessTextures = 512;  // Material.dataTextures.x
UMBRA_CONST int kSceneTransmissionTextures = 1024;     // Material.dataTextures.y
UMBRA_CONST int kScenePositionalLights = 2048;  // point or spot
UMBRA_CONST int kSceneSpotLights = 4096;
UMBRA_CONST int kSceneDirectionalLights = 8192;
UMBRA_CONST int kScenePhongMaterials = 16384;  // Material.info.x kModelPhong
UMBRA_CONST int kSceneBlinnMaterials = 32768;  // Material.info.x kModelBlinn
// The scene's tone map (SceneUniforms.tracing.x), unless it is kToneMapClamp.
UMBRA_CONST int kSceneToneMapNone = 65536;
UMBRA_CONST int kSceneToneMapReinhard = 131072;
UMBRA_CONST int kSceneToneMapAces = 262144;
UMBRA_CONST int kSceneToneMapPbrNeutral = 524288;
UMBRA_CONST int kSceneBilinearFiltering = 1048576;  // Texture.sampling.z kFilterLinear
UMBRA_CONST int kSceneNearestFiltering = 2097152;   // Texture.sampling.z kFilterNearest
// Some plane's Plane.info.y has kSurfaceMasked, kSurfaceTranslucent (a plane is never
// single-sided): without, a plane's candidate costs no test, however the BVH's need theirs.
UMBRA_CONST int kSceneMaskedPlanes = 4194304;
UMBRA_CONST int kSceneTranslucentPlanes = 8388608;
// Some translucent primitive's material samples a texture for its τ (§4, lightThrough): a
// blended material's base colour, a glTF one's base colour, metallic-roughness or transmission.
UMBRA_CONST int kSceneTranslucentTextures = 16777216;
// Some TriangleAttributes' colour is not white: some triangle has vertex colours or alphas.
UMBRA_CONST int kSceneVertexColours = 33554432;
UMBRA_CONST int kSceneFeaturesAll = 67108863;

// shading.md §5: SceneUniforms.tracing.x.
UMBRA_CONST int kToneMapClamp = 0;
UMBRA_CONST int kToneMapNone = 1;
UMBRA_CONST int kToneMapReinhard = 2;
UMBRA_CONST int kToneMapAces = 3;
UMBRA_CONST int kToneMapPbrNeutral = 4;

// shading.md §7: the deepest ray tree (scene maxDepth), the pending rays its depth-first
// walk can hold (two per level, and one blending ray), the secondary rays a sample may trace,
// and the weight below which a ray is not traced.
UMBRA_CONST int kMaxRayDepth = 8;
UMBRA_CONST int kRayStackSize = 2 * kMaxRayDepth + 1;
UMBRA_CONST int kSecondaryRayBudget = 64;
UMBRA_CONST float kSmallestRayWeight = 1.0f / 256.0f;

// shading.md §3a: how a texture axis treats coordinates outside [0, 1].
UMBRA_CONST int kWrapRepeat = 0;
UMBRA_CONST int kWrapClamp = 1;
UMBRA_CONST int kWrapMirror = 2;

// shading.md §3a: Texture.sampling.z, how a texture is filtered, and .w, how its 8-bit
// channels decode.
UMBRA_CONST int kFilterLinear = 0;
UMBRA_CONST int kFilterNearest = 1;
UMBRA_CONST int kTexelsSrgb = 0;    // colour textures: RGB sRGB-encoded, alpha linear
UMBRA_CONST int kTexelsLinear = 1;  // data textures (§3b): every channel linear
// shading.md §3a: the texel buffer's first words are the linear value of each 8-bit sRGB code
// c, the float's bits at [c]; the images' texels follow. One table that both backends read,
// so that their texels decode identically; a texel fetch, where lavapipe loads from a
// storage buffer at a lane's own index in a loop over the lanes.
UMBRA_CONST int kSrgbTableTexels = 256;

UMBRA_CONST int kNoTexture = -1;     // Material.textures, .dataTextures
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

// IEEE +infinity: no hit yet, a directional light's shadow ray, a box the ray misses. GLSL
// has no such literal, so it is given by its bits; glslang does not fold uintBitsToFloat
// into a const initializer, hence the macro on that side.
UMBRA_CONST uint kInfinityBits = 0x7f800000u;
#ifdef __cplusplus
UMBRA_CONST float kInfinity = std::bit_cast<float>(kInfinityBits);
#else
#define kInfinity uintBitsToFloat(kInfinityBits)
#endif

// Floats carry the suffix f, valid in GLSL too, so that both compilers round the same
// literal to the same float.

// shading.md §2: no hit when |D · n| is below this (plane), or |det| (triangle).
UMBRA_CONST float kPlaneParallelLimit = 1e-8f;
UMBRA_CONST float kTriangleParallelLimit = 1e-12f;

// shading.md §3a: a texture coordinate beyond this (or NaN) reads as 0, as floor() would
// give no index.
UMBRA_CONST float kLargestTextureCoordinate = 1e30f;

// shading.md §3b: no normal mapping where a triangle's uv area |r| is below this, or where
// the tangent, made perpendicular to N, is shorter than this.
UMBRA_CONST float kSmallestTangentUvArea = 1e-20f;
UMBRA_CONST float kSmallestTangent = 1e-12f;

// The slab test (bvh.glsl boxEntry): 1 + 2 gamma(3) (PBRT), the most its rounding can make
// the exit too early, so a box that a ray touches is never missed.
UMBRA_CONST float kBoxSlack = 1.00000036f;
// Ray direction components smaller than this are replaced by ±this before inverting, so the
// slab test never multiplies 0 by infinity.
UMBRA_CONST float kSmallestDirection = 1e-30f;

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
    vec4 exposure;        // x = 2^exposure (shading.md §5)
    ivec4 tracing;        // x = tone map (kToneMap*), y = maxDepth, z = the kSurface* bits
                          // of any primitive, w = 1 if some hit may have children (§7: a
                          // material reflects or transmits and maxDepth > 0, or blends)
};
#ifdef __cplusplus
static_assert(sizeof(SceneUniforms) == 192);
static_assert(offsetof(SceneUniforms, cameraPosition) == 0);
static_assert(offsetof(SceneUniforms, cameraRight) == 16);
static_assert(offsetof(SceneUniforms, cameraUp) == 32);
static_assert(offsetof(SceneUniforms, cameraForward) == 48);
static_assert(offsetof(SceneUniforms, background) == 64);
static_assert(offsetof(SceneUniforms, ambient) == 80);
static_assert(offsetof(SceneUniforms, image) == 96);
static_assert(offsetof(SceneUniforms, counts) == 112);
static_assert(offsetof(SceneUniforms, options) == 128);
static_assert(offsetof(SceneUniforms, bvh) == 144);
static_assert(offsetof(SceneUniforms, exposure) == 160);
static_assert(offsetof(SceneUniforms, tracing) == 176);
#endif

// Push constants of one dispatch. The image is rendered in tiles (DESIGN.md "Vulkan"), into
// a buffer that holds a band: the pixels [x, z) x [y, w) of the full image, a region's
// columns (cli.md --region) and some of its rows, so that no buffer exceeds
// maxStorageBufferRange. Pixel (px, py) is element (py - y) * (z - x) + (px - x) of the band.
struct TileConstants {
    ivec4 origin;  // xy = the tile's first pixel of the full image; zw unused
    ivec4 band;    // xy = the band's first pixel, zw = its end column and end row
};
#ifdef __cplusplus
static_assert(sizeof(TileConstants) == 32);
#endif

struct Sphere {
    vec4 centerRadius;  // xyz = centre S, w = radius r
    ivec4 info;         // x = material, y = kSurface* bits
};
UMBRA_CONST int kSphereWords = 2;
#ifdef __cplusplus
static_assert(sizeof(Sphere) == 32);
static_assert(sizeof(Sphere) == 16 * kSphereWords);
static_assert(offsetof(Sphere, centerRadius) == 0);
static_assert(offsetof(Sphere, info) == 16);
#endif

struct Plane {
    vec4 point;   // xyz = Q
    vec4 normal;  // xyz = n, as given (any non-zero length)
    ivec4 info;   // x = material, y = kSurface* bits
};
UMBRA_CONST int kPlaneWords = 3;
#ifdef __cplusplus
static_assert(sizeof(Plane) == 48);
static_assert(sizeof(Plane) == 16 * kPlaneWords);
static_assert(offsetof(Plane, point) == 0);
static_assert(offsetof(Plane, normal) == 16);
static_assert(offsetof(Plane, info) == 32);
#endif

struct Triangle {
    vec4 vertex0;  // xyz, counter-clockwise seen from the front
    vec4 vertex1;
    vec4 vertex2;
    vec4 normal0;  // xyz vertex normals, with kTriangleVertexNormals
    vec4 normal1;
    vec4 normal2;
    ivec4 info;    // x = material, y = kTriangle* bits, z = its attributes (index into the
                   // TriangleAttributes and TriangleTangents, or kNoAttributes),
                   // w = kSurface* bits
};
UMBRA_CONST int kTriangleWords = 7;
#ifdef __cplusplus
static_assert(sizeof(Triangle) == 112);
static_assert(sizeof(Triangle) == 16 * kTriangleWords);
static_assert(offsetof(Triangle, vertex0) == 0);
static_assert(offsetof(Triangle, vertex1) == 16);
static_assert(offsetof(Triangle, vertex2) == 32);
static_assert(offsetof(Triangle, normal0) == 48);
static_assert(offsetof(Triangle, normal1) == 64);
static_assert(offsetof(Triangle, normal2) == 80);
static_assert(offsetof(Triangle, info) == 96);
#endif

// What only some triangles carry (shading.md §3a), kept apart so that plain meshes do not
// pay for it: per corner the texture coordinates of sets 0 and 1 and the vertex colour.
struct TriangleAttributes {
    vec4 texcoords0;  // corner 0: xy = set 0, zw = set 1 ((0, 0) where absent)
    vec4 texcoords1;
    vec4 texcoords2;
    vec4 color0;      // corner 0: linear RGB and alpha (opaque white where absent)
    vec4 color1;
    vec4 color2;
};
UMBRA_CONST int kTriangleAttributesWords = 6;
#ifdef __cplusplus
static_assert(sizeof(TriangleAttributes) == 96);
static_assert(sizeof(TriangleAttributes) == 16 * kTriangleAttributesWords);
static_assert(offsetof(TriangleAttributes, texcoords0) == 0);
static_assert(offsetof(TriangleAttributes, texcoords1) == 16);
static_assert(offsetof(TriangleAttributes, texcoords2) == 32);
static_assert(offsetof(TriangleAttributes, color0) == 48);
static_assert(offsetof(TriangleAttributes, color1) == 64);
static_assert(offsetof(TriangleAttributes, color2) == 80);
#endif

// The glTF tangents of a triangle's corners (shading.md §3b), beside its TriangleAttributes
// (same index). Only a scene with some TANGENT has them, one for every triangle with
// attributes; a triangle without kTriangleTangents ignores its own.
struct TriangleTangents {
    vec4 tangent0;  // corner 0: xyz = T, w = the bitangent's sign
    vec4 tangent1;
    vec4 tangent2;
};
UMBRA_CONST int kTriangleTangentsWords = 3;
#ifdef __cplusplus
static_assert(sizeof(TriangleTangents) == 48);
static_assert(sizeof(TriangleTangents) == 16 * kTriangleTangentsWords);
static_assert(offsetof(TriangleTangents, tangent0) == 0);
static_assert(offsetof(TriangleTangents, tangent1) == 16);
static_assert(offsetof(TriangleTangents, tangent2) == 32);
#endif

// A material's parameters. Textures are named by their index in the Texture array (a texture
// there is one use of an image: its coordinate set and transform come with it).
struct Material {
    vec4 ambient;       // xyz = A_M, w = the normal map's scale (§3b)
    vec4 diffuse;       // xyz = D_M (or glTF's base colour factor, §8), w = alpha (§2a)
    vec4 specular;      // xyz = S_M, w = shininess
    vec4 emissive;      // xyz = E_M, w = alphaCutoff
    vec4 reflective;    // xyz = k_r, or F0 with kMaterialFresnel (§7); w = f90
    vec4 transmissive;  // xyz = k_t, w = ior
    vec4 metallicRoughness;  // kMaterialMetallicRoughness (§8): x = metallic, y = roughness,
                             // z = transmission factors; w = the occlusion strength (§3b)
    ivec4 info;         // x = model (kModelPhong, kModelBlinn), y = alphaMode (kAlpha*),
                        // z = kMaterial* bits
    ivec4 textures;     // x = diffuse (base colour), y = emissive, z = normal, w = occlusion
                        // texture (an index, or kNoTexture)
    ivec4 dataTextures;  // x = metallic-roughness, y = transmission texture (§8)
};
UMBRA_CONST int kMaterialWords = 10;
#ifdef __cplusplus
static_assert(sizeof(Material) == 160);
static_assert(sizeof(Material) == 16 * kMaterialWords);
static_assert(offsetof(Material, ambient) == 0);
static_assert(offsetof(Material, diffuse) == 16);
static_assert(offsetof(Material, specular) == 32);
static_assert(offsetof(Material, emissive) == 48);
static_assert(offsetof(Material, reflective) == 64);
static_assert(offsetof(Material, transmissive) == 80);
static_assert(offsetof(Material, metallicRoughness) == 96);
static_assert(offsetof(Material, info) == 112);
static_assert(offsetof(Material, textures) == 128);
static_assert(offsetof(Material, dataTextures) == 144);
#endif

// A use of an image by materials (shading.md §3a): where its texels are, how they are
// sampled, and which texture coordinates reach it, after KHR_texture_transform:
// uv' = (dot(transformU.xy, uv) + transformU.z, dot(transformV.xy, uv) + transformV.z).
struct Texture {
    ivec4 image;       // x = width, y = height, z = its first texel in the texel buffer,
                       // w = the texture coordinate set it reads (0 or 1)
    ivec4 sampling;    // x = wrap along u (kWrapRepeat, kWrapClamp, kWrapMirror), y = along v,
                       // z = kFilterLinear or kFilterNearest, w = kTexelsSrgb or kTexelsLinear
                       // (which the call site that samples its slot also names)
    vec4 transformU;   // xy = (cos(r) sx, sin(r) sy), z = offset x
    vec4 transformV;   // xy = (-sin(r) sx, cos(r) sy), z = offset y
};
UMBRA_CONST int kTextureWords = 4;
#ifdef __cplusplus
static_assert(sizeof(Texture) == 64);
static_assert(sizeof(Texture) == 16 * kTextureWords);
static_assert(offsetof(Texture, image) == 0);
static_assert(offsetof(Texture, sampling) == 16);
static_assert(offsetof(Texture, transformU) == 32);
static_assert(offsetof(Texture, transformV) == 48);
#endif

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
#ifdef __cplusplus
static_assert(sizeof(Light) == 112);
static_assert(sizeof(Light) == 16 * kLightWords);
static_assert(offsetof(Light, position) == 0);
static_assert(offsetof(Light, direction) == 16);
static_assert(offsetof(Light, diffuse) == 32);
static_assert(offsetof(Light, specular) == 48);
static_assert(offsetof(Light, attenuation) == 64);
static_assert(offsetof(Light, cone) == 80);
static_assert(offsetof(Light, info) == 96);
#endif

// An inner node of the 4-wide BVH over the spheres and triangles (planes are unbounded and
// stay outside), holding the boxes of its up to kBvhWidth children, so that one fetch tests
// them all; node 0 is the root, and nodes are in depth-first order. The boxes are stored
// axis by axis, one child per component, and the integers apart from the floats (a NaN bit
// pattern need not survive a float register). Child c is children[c], a traversal
// reference (below): an inner child's node index, or a leaf. A node with fewer children
// fills the rest with kBvhEmptyChild behind a box that no ray enters (every bound
// +infinity: the slab test's entry is infinity or it misses).
#ifdef __cplusplus
// glm::vec4's operator[] is a switch, which GCC does not vectorize; std::array's it does.
using ChildFloats = std::array<float, 4>;
#else
#define ChildFloats vec4
#endif
UMBRA_CONST int kBvhWidth = 4;
struct UMBRA_CACHE_LINE BvhNode {
    ChildFloats lowerX;  // child c's box spans [lowerX[c], upperX[c]] along x
    ChildFloats upperX;
    ChildFloats lowerY;  // along y likewise
    ChildFloats upperY;
    ChildFloats lowerZ;  // along z likewise
    ChildFloats upperZ;
    ivec4 children;      // child c's reference
};
// Seven slots, padded in C++ to 128 bytes (two of the CPU's cache lines, fetched together);
// the shader reads the first seven of each eight.
UMBRA_CONST int kBvhNodeWords = 8;
#ifdef __cplusplus
static_assert(sizeof(BvhNode) == 128);
static_assert(sizeof(BvhNode) == 16 * kBvhNodeWords);
static_assert(offsetof(BvhNode, lowerX) == 0);
static_assert(offsetof(BvhNode, upperX) == 16);
static_assert(offsetof(BvhNode, lowerY) == 32);
static_assert(offsetof(BvhNode, upperY) == 48);
static_assert(offsetof(BvhNode, lowerZ) == 64);
static_assert(offsetof(BvhNode, upperZ) == 80);
static_assert(offsetof(BvhNode, children) == 96);
static_assert(sizeof(ChildFloats) == 16);
#endif
// A traversal reference (bvh.glsl leafFirstOf, leafCountOf) is an inner node's index
// (>= 0), or a leaf, negative: ~(first << kBvhLeafCountBits | count), its count in the low
// bits and its first entry in the BVH primitive list above them.
UMBRA_CONST int kBvhLeafCountBits = 4;
UMBRA_CONST int kBvhLeafCountMask = (1 << kBvhLeafCountBits) - 1;
// A leaf of no primitives (first 0, count 0): a node's unused child.
UMBRA_CONST int kBvhEmptyChild = ~0;
// A leaf holds at most this many primitives, a count that fits in kBvhLeafCountBits.
UMBRA_CONST int kBvhMaxLeafSize = 8;
#ifdef __cplusplus
// The builder's limit (2^27 primitives), so that a leaf's first entry fits above its count
// in a non-negative int.
UMBRA_CONST int kBvhMaxPrimitives = 1 << (31 - kBvhLeafCountBits);
static_assert(kBvhMaxLeafSize <= kBvhLeafCountMask, "a leaf's count must fit in its bits");
#endif

// The rays a render traced (cli.md `umbra bench`): every closestHit and transmittance query is
// one. A 64-bit count in two words, x = low, y = high, because 64-bit atomics are optional
// in Vulkan; the backend zeroes it before the first tile.
struct RayCounter {
    uvec4 rays;
};
#ifdef __cplusplus
static_assert(sizeof(RayCounter) == 16);
#endif

// The BVH primitive list (binding kBindingBvhPrimitives) holds primitive ids (above): the
// leaves' primitives, leaf after leaf. Triangles are stored in the order they appear there.

#ifdef __cplusplus
}  // namespace umbra::gpu
#endif
#undef UMBRA_CONST
#undef UMBRA_CACHE_LINE
#endif
