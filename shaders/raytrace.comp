// Mirrors host/reference/raytrace.cpp
#version 450
#extension GL_GOOGLE_include_directive : require
#ifndef UMBRA_NO_SUBGROUP_ARITHMETIC
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#endif

layout(local_size_x_id = 0, local_size_y_id = 1) in;  // workgroup size: specialization constants 0 and 1

#include "layout.h"

// The kSurface* tests that some primitive of the scene needs (SceneUniforms.tracing.z, which
// the C++ reads instead): the backend sets it per scene, so a scene without single-sided,
// masked or translucent surfaces pays nothing for them. The default is correct for any scene.
layout(constant_id = 2) const int sceneSurfaceTests = kSurfaceTestsAll;
// Whether some hit of the scene may have children (SceneUniforms.tracing.w): without, the
// ray tree is the camera ray alone and the stack is not needed.
layout(constant_id = 3) const bool sceneSpawnsRays = true;
// What the scene holds (layout.h kScene* bits, PackedScene::features): the paths of what it
// lacks compile to nothing. The default is correct for any scene.
layout(constant_id = 4) const int sceneFeatures = kSceneFeaturesAll;
bool sceneHas(int feature) { return (sceneFeatures & feature) != 0; }

// The buffers, before the includes that read them (camera, intersect, bvh, shade). The
// scene's arrays are texel buffers of words (layout.h), read back into their structs here.
layout(std430, set = 0, binding = kBindingScene) readonly buffer SceneBlock { SceneUniforms scene; };
layout(set = 0, binding = kBindingSpheres) uniform usamplerBuffer sphereWords;
layout(set = 0, binding = kBindingPlanes) uniform usamplerBuffer planeWords;
layout(set = 0, binding = kBindingTriangles) uniform usamplerBuffer triangleWords;
layout(set = 0, binding = kBindingMaterials) uniform usamplerBuffer materialWords;
layout(set = 0, binding = kBindingLights) uniform usamplerBuffer lightWords;
layout(set = 0, binding = kBindingBvhNodes) uniform usamplerBuffer bvhNodeWords;
layout(set = 0, binding = kBindingBvhPrimitives) uniform usamplerBuffer bvhPrimitiveWords;
layout(set = 0, binding = kBindingTriangleAttributes) uniform usamplerBuffer triangleAttributeWords;
layout(set = 0, binding = kBindingTextures) uniform usamplerBuffer textureWords;
layout(set = 0, binding = kBindingTexels) uniform usamplerBuffer texelWords;
layout(set = 0, binding = kBindingTriangleTangents) uniform usamplerBuffer triangleTangentWords;
layout(std430, set = 0, binding = kBindingImage) writeonly buffer ImageBuffer { vec4 pixels[]; };
layout(std430, set = 0, binding = kBindingRayCounter) buffer RayCounterBuffer { RayCounter counter; };
layout(push_constant) uniform TilePush { TileConstants tile; };

// Slot `slot` of the struct at `index` in an array of kWords-slot structs.
vec4 floatSlot(usamplerBuffer words, int index, int kWords, int slot) {
    return uintBitsToFloat(texelFetch(words, index * kWords + slot));
}
ivec4 intSlot(usamplerBuffer words, int index, int kWords, int slot) {
    return ivec4(texelFetch(words, index * kWords + slot));
}

Sphere sphereAt(int i) {
    return Sphere(floatSlot(sphereWords, i, kSphereWords, 0),
                  intSlot(sphereWords, i, kSphereWords, 1));
}
Plane planeAt(int i) {
    return Plane(floatSlot(planeWords, i, kPlaneWords, 0), floatSlot(planeWords, i, kPlaneWords, 1),
                 intSlot(planeWords, i, kPlaneWords, 2));
}
Triangle triangleAt(int i) {
    return Triangle(floatSlot(triangleWords, i, kTriangleWords, 0),
                    floatSlot(triangleWords, i, kTriangleWords, 1),
                    floatSlot(triangleWords, i, kTriangleWords, 2),
                    floatSlot(triangleWords, i, kTriangleWords, 3),
                    floatSlot(triangleWords, i, kTriangleWords, 4),
                    floatSlot(triangleWords, i, kTriangleWords, 5),
                    intSlot(triangleWords, i, kTriangleWords, 6));
}
TriangleAttributes triangleAttributesAt(int i) {
    return TriangleAttributes(floatSlot(triangleAttributeWords, i, kTriangleAttributesWords, 0),
                              floatSlot(triangleAttributeWords, i, kTriangleAttributesWords, 1),
                              floatSlot(triangleAttributeWords, i, kTriangleAttributesWords, 2),
                              floatSlot(triangleAttributeWords, i, kTriangleAttributesWords, 3),
                              floatSlot(triangleAttributeWords, i, kTriangleAttributesWords, 4),
                              floatSlot(triangleAttributeWords, i, kTriangleAttributesWords, 5));
}
TriangleTangents triangleTangentsAt(int i) {
    return TriangleTangents(floatSlot(triangleTangentWords, i, kTriangleTangentsWords, 0),
                            floatSlot(triangleTangentWords, i, kTriangleTangentsWords, 1),
                            floatSlot(triangleTangentWords, i, kTriangleTangentsWords, 2));
}
Material materialAt(int i) {
    return Material(floatSlot(materialWords, i, kMaterialWords, 0),
                    floatSlot(materialWords, i, kMaterialWords, 1),
                    floatSlot(materialWords, i, kMaterialWords, 2),
                    floatSlot(materialWords, i, kMaterialWords, 3),
                    floatSlot(materialWords, i, kMaterialWords, 4),
                    floatSlot(materialWords, i, kMaterialWords, 5),
                    floatSlot(materialWords, i, kMaterialWords, 6),
                    intSlot(materialWords, i, kMaterialWords, 7),
                    intSlot(materialWords, i, kMaterialWords, 8),
                    intSlot(materialWords, i, kMaterialWords, 9));
}
Texture textureAt(int i) {
    return Texture(intSlot(textureWords, i, kTextureWords, 0),
                   intSlot(textureWords, i, kTextureWords, 1),
                   floatSlot(textureWords, i, kTextureWords, 2),
                   floatSlot(textureWords, i, kTextureWords, 3));
}
Light lightAt(int i) {
    return Light(floatSlot(lightWords, i, kLightWords, 0), floatSlot(lightWords, i, kLightWords, 1),
                 floatSlot(lightWords, i, kLightWords, 2), floatSlot(lightWords, i, kLightWords, 3),
                 floatSlot(lightWords, i, kLightWords, 4), floatSlot(lightWords, i, kLightWords, 5),
                 intSlot(lightWords, i, kLightWords, 6));
}
BvhNode bvhNodeAt(int i) {
    return BvhNode(floatSlot(bvhNodeWords, i, kBvhNodeWords, 0),
                   floatSlot(bvhNodeWords, i, kBvhNodeWords, 1),
                   floatSlot(bvhNodeWords, i, kBvhNodeWords, 2),
                   floatSlot(bvhNodeWords, i, kBvhNodeWords, 3),
                   floatSlot(bvhNodeWords, i, kBvhNodeWords, 4),
                   floatSlot(bvhNodeWords, i, kBvhNodeWords, 5),
                   intSlot(bvhNodeWords, i, kBvhNodeWords, 6));
}
int bvhPrimitiveAt(int i) { return int(texelFetch(bvhPrimitiveWords, i).x); }
uint texelAt(int i) { return texelFetch(texelWords, i).x; }

#include "camera.glsl"
#include "intersect.glsl"
#include "bvh.glsl"
#include "shade.glsl"

// A ray of a sample's tree (shading.md §7), traced or waiting to be: its weight W and depth.
struct TreeRay {
    Ray ray;
    vec3 weight;
    int depth;
};

// --- shading.md §7 steps 1 and 2: the weights w_r and w_t of a hit, and the direction of
// its transmitted ray ---
void splitWeights(Ray ray, Surface surface, Material material, out vec3 reflected,
                  out vec3 transmitted, out vec3 transmittedDirection) {
    precise vec3 D = ray.direction;
    precise vec3 N = surface.normal;
    precise float cosTheta = clamp(-dot(D, N), 0.0, 1.0);
    precise vec3 kr = vec3(material.reflective);
    precise vec3 kt = vec3(material.transmissive);
    precise float f90 = material.reflective.w;
    precise float ior = material.transmissive.w;
    bool thin = (material.info.z & kMaterialThin) != 0;

    // Step 2's geometry, when the surface refracts: η, q and total internal reflection.
    bool refracts = !thin && kt != vec3(0.0);
    precise float eta = surface.front ? 1.0 / ior : ior;
    precise float q = 1.0 - eta * eta * (1.0 - cosTheta * cosTheta);
    bool totalInternalReflection = refracts && q < 0.0;

    precise vec3 wr = kr;
    precise vec3 wt = kt;
    if ((material.info.z & kMaterialFresnel) != 0) {
        // Schlick, with the cosine of the less dense side: F reaches f90 at the critical angle.
        precise float c = refracts && eta > 1.0 && q >= 0.0 ? sqrt(q) : cosTheta;
        precise float m = 1.0 - c;
        precise float m2 = m * m;
        precise vec3 F = totalInternalReflection ? vec3(f90) : kr + (f90 - kr) * (m2 * m2 * m);
        wr = F;
        wt = kt * (1.0 - F);
    }
    transmittedDirection = D;
    if (totalInternalReflection) {
        wr = wr + wt;
        wt = vec3(0.0);
    } else if (refracts) {
        transmittedDirection = normalize(eta * D + (eta * cosTheta - sqrt(q)) * N);
    }
    reflected = wr;
    transmitted = wt;
}

// shading.md §7: a child is traced only if the largest channel of its weight is >= 1/256.
bool worthTracing(vec3 weight) {
    return max(weight.x, max(weight.y, weight.z)) >= kSmallestRayWeight;
}

// --- shading.md §7 step 3: the children of a hit (coverage `alpha`), in the order they are
// traced: reflection, transmission, blending ---
int childRays(TreeRay parent, Surface surface, Material material, float alpha,
              out TreeRay children[3]) {
    if (!sceneSpawnsRays) return 0;
    precise vec3 D = parent.ray.direction;
    precise vec3 N = surface.normal;
    precise vec3 P = surface.position;
    precise vec3 offset = surface.geometricNormal * rayOffset(P);
    int count = 0;
    if ((material.info.z & kMaterialUnlit) == 0 && parent.depth < scene.tracing.y) {
        precise vec3 reflected;
        precise vec3 transmitted;
        precise vec3 transmittedDirection;
        splitWeights(parent.ray, surface, material, reflected, transmitted, transmittedDirection);
        precise vec3 weight = parent.weight * (alpha * reflected);
        if (worthTracing(weight)) {
            children[count] = TreeRay(Ray(P + offset, normalize(D - 2.0 * dot(D, N) * N)), weight,
                                      parent.depth + 1);
            count = count + 1;
        }
        weight = parent.weight * (alpha * transmitted);
        if (worthTracing(weight)) {
            children[count] = TreeRay(Ray(P - offset, transmittedDirection), weight,
                                      parent.depth + 1);
            count = count + 1;
        }
    }
    if (alpha < 1.0) {
        precise vec3 weight = parent.weight * (1.0 - alpha);
        if (worthTracing(weight)) {
            children[count] = TreeRay(Ray(P - offset, D), weight, parent.depth);
            count = count + 1;
        }
    }
    return count;
}

// --- shading.md §5: a sample's colour after exposure, by the scene's tone map ---
precise vec3 toneMap(vec3 c, int mode) {
    if (sceneHas(kSceneToneMapNone) && mode == kToneMapNone) return c;
    if (sceneHas(kSceneToneMapReinhard) && mode == kToneMapReinhard) return c / (1.0 + c);
    if (sceneHas(kSceneToneMapAces) && mode == kToneMapAces) {
        return clamp(c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
    }
    if (sceneHas(kSceneToneMapPbrNeutral) && mode == kToneMapPbrNeutral) {
        // Khronos PBR Neutral: 0.0576 = 0.24², 0.52 = 0.76 - 0.24.
        precise float m = min(c.x, min(c.y, c.z));
        precise float offset = m < 0.08 ? m - 6.25 * m * m : 0.04;
        precise vec3 shifted = c - offset;
        precise float peak = max(shifted.x, max(shifted.y, shifted.z));
        if (peak < 0.76) return shifted;
        precise float newPeak = 1.0 - 0.0576 / (peak - 0.52);
        shifted = shifted * (newPeak / peak);
        precise float s = 1.0 - 1.0 / (0.15 * (peak - newPeak) + 1.0);
        return (1.0 - s) * shifted + s * vec3(newPeak);
    }
    return clamp(c, 0.0, 1.0);
}

// --- shading.md §7: what one ray of a tree adds to its sample, W ⊗ α lit at its hit (or
// W ⊗ the background), and its hit's children; or, for a debug output (cli.md --aov), that
// of the camera ray's hit and no children. The debug outputs are read here, at the one hit
// that shades, so that the shader holds one copy of closestHit, hitSurface and shade: the
// compiler inlines each call site, and lavapipe's pipeline build grows with every copy ---
precise vec3 traceRay(TreeRay tree, int aov, out TreeRay children[3], out int count) {
    count = 0;
    precise Hit hit;
    if (!closestHit(tree.ray, 0.0, hit)) {
        if (aov != kAovNone) return vec3(aov == kAovPrimitive ? float(kNoPrimitive) : 0.0);
        return tree.weight * vec3(scene.background);
    }
    if (aov == kAovDepth) return vec3(hit.t);
    if (aov == kAovPrimitive) return vec3(float(hit.primitive));
    precise Surface surface = hitSurface(tree.ray, hit);
    if (aov == kAovNormal) return 0.5 * surface.normal + 0.5;
    Material material =
        materialAtSurface(materialAt(surface.material), surface.texcoords, surface.color);
    precise float alpha = material.info.y == kAlphaBlend ? material.diffuse.w : 1.0;
    float shadow;
    precise vec3 lit = shade(tree.ray, surface, material, shadow);
    if (aov == kAovShadow) {
        int lights = scene.counts.w;
        return vec3(lights == 0 ? 0.0 : shadow / float(lights));
    }
    count = childRays(tree, surface, material, alpha, children);
    return tree.weight * (alpha * lit);
}

// --- shading.md §7 and §5: one sample: the sum over its ray tree, traced depth first from
// an explicit stack, then exposed and tone-mapped; a debug output as it is. traceRay has one
// call site, because the shader compiler inlines each one ---
precise vec3 traceSample(Ray cameraRay, int aov) {
    TreeRay pending[kRayStackSize];
    pending[0] = TreeRay(cameraRay, vec3(1.0), 0);
    int size = 1;
    precise vec3 color = vec3(0.0);
    // The camera ray, then at most kSecondaryRayBudget secondary rays in depth-first order;
    // children are pushed last first, so that they are traced in their order.
    for (int traced = 0; traced <= kSecondaryRayBudget && size > 0; ++traced) {
        size = size - 1;
        TreeRay children[3];
        int count;
        color = color + traceRay(pending[size], aov, children, count);
        for (int i = count - 1; i >= 0; --i) {
            pending[size] = children[i];
            size = size + 1;
        }
    }
    if (aov != kAovNone) return color;
    return toneMap(color * scene.exposure.x, scene.tracing.x);
}

// --- shading.md §1 and §5: n x n samples, each tone-mapped, then averaged; a debug output
// from the first sample only (cli.md). One loop for both: one call site of traceSample ---
precise vec3 renderPixel(int x, int y, int aov) {
    int n = scene.image.z;
    int taken = aov == kAovNone ? n : 1;
    precise vec3 sum = vec3(0.0);
    for (int j = 0; j < taken; ++j) {
        for (int i = 0; i < taken; ++i) {
            precise vec2 s = samplePosition(i, j, n);
            sum = sum + traceSample(cameraRay(float(x) + s.x, float(y) + s.y), aov);
        }
    }
    return sum / float(taken * taken);
}

// Adds n to the 64-bit count in two words: one add of n < 2^32 carries at most once.
void countRays(uint n) {
    uint before = atomicAdd(counter.rays.x, n);
    if (before + n < before) atomicAdd(counter.rays.y, 1u);
}

// This invocation's pixel in its workgroup. lavapipe runs 8 consecutive invocations as the
// lanes of one SIMD row, and pays for the longest of their rays: so each 8 cover a 4x2 block
// rather than a row of 8, whose rays meet more of the same boxes (spheres 1.07-1.16x). A
// GPU's 32 or 64 lanes cover the same area either way. Rows of 8 where the workgroup cannot
// be cut into such blocks.
ivec2 lanePixel() {
    uvec2 size = gl_WorkGroupSize.xy;
    if (size.x % 4u != 0u || size.y % 2u != 0u) return ivec2(gl_LocalInvocationID.xy);
    uint block = gl_LocalInvocationIndex / 8u;
    uint lane = gl_LocalInvocationIndex % 8u;
    uint blocksPerRow = size.x / 4u;
    return ivec2(block % blocksPerRow * 4u + lane % 4u, block / blocksPerRow * 2u + lane / 4u);
}

// One invocation per pixel of the tile; the image buffer holds the band of pixels
// tile.band (layout.h TileConstants). Its rays (bvh.glsl raysCast) are summed over the
// subgroup, so that the counter in device memory takes one atomic per subgroup, without a
// barrier: lavapipe runs a shader with barriers as coroutines, and toycar was 1.08x and
// whitted 1.02-1.06x slower when the sum was a workgroup's in shared memory. A device without
// subgroup arithmetic (optional in Vulkan 1.1; the backend then defines
// UMBRA_NO_SUBGROUP_ARITHMETIC) counts invocation by invocation.
void main() {
    ivec2 pixel = tile.origin.xy + ivec2(gl_WorkGroupID.xy * gl_WorkGroupSize.xy) + lanePixel();
    uint rays = 0u;
    if (pixel.x < tile.band.z && pixel.y < tile.band.w) {
        int index = (pixel.y - tile.band.y) * (tile.band.z - tile.band.x) + pixel.x - tile.band.x;
        pixels[index] = vec4(renderPixel(pixel.x, pixel.y, scene.options.x), 1.0);
        rays = raysCast;
    }
#ifdef UMBRA_NO_SUBGROUP_ARITHMETIC
    if (rays > 0u) countRays(rays);
#else
    uint subgroupRays = subgroupAdd(rays);
    if (subgroupElect()) countRays(subgroupRays);
#endif
}
