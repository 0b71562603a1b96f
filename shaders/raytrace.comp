// Mirrors host/reference/raytrace.cpp
#version 450
#extension GL_GOOGLE_include_directive : require

layout(local_size_x_id = 0, local_size_y_id = 1) in;  // workgroup size: specialization constants 0 and 1

#include "layout.h"

// The buffers, before the includes that read them (camera, intersect, bvh, shade). The
// scene's arrays are texel buffers of words (layout.h), read back into their structs here.
layout(std140, set = 0, binding = kBindingScene) uniform SceneBlock { SceneUniforms scene; };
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
Material materialAt(int i) {
    return Material(floatSlot(materialWords, i, kMaterialWords, 0),
                    floatSlot(materialWords, i, kMaterialWords, 1),
                    floatSlot(materialWords, i, kMaterialWords, 2),
                    floatSlot(materialWords, i, kMaterialWords, 3),
                    intSlot(materialWords, i, kMaterialWords, 4),
                    intSlot(materialWords, i, kMaterialWords, 5));
}
Texture textureAt(int i) {
    return Texture(intSlot(textureWords, i, kTextureWords, 0),
                   intSlot(textureWords, i, kTextureWords, 1));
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
                   intSlot(bvhNodeWords, i, kBvhNodeWords, 3));
}
int bvhPrimitiveAt(int i) { return int(texelFetch(bvhPrimitiveWords, i).x); }
uint texelAt(int i) { return texelFetch(texelWords, i).x; }

#include "camera.glsl"
#include "intersect.glsl"
#include "bvh.glsl"
#include "shade.glsl"

// --- shading.md §2, §5 and cli.md --aov: one sample ---
precise vec3 traceSample(Ray ray, int aov) {
    precise Hit hit;
    if (!closestHit(ray, 0.0, hit)) {
        if (aov == kAovNone) return clamp(vec3(scene.background), 0.0, 1.0);
        if (aov == kAovPrimitive) return vec3(float(kNoPrimitive));
        return vec3(0.0);
    }
    if (aov == kAovDepth) return vec3(hit.t);
    if (aov == kAovPrimitive) return vec3(float(hit.primitive));

    precise Surface surface = hitSurface(ray, hit);
    if (aov == kAovNormal) return 0.5 * surface.normal + 0.5;

    int visibleLights = 0;
    precise vec3 lit = shade(ray, surface, visibleLights);
    if (aov == kAovShadow) {
        int lights = scene.counts.w;
        return vec3(lights == 0 ? 0.0 : float(visibleLights) / float(lights));
    }
    return clamp(lit, 0.0, 1.0);
}

// --- shading.md §1 and §5: n x n samples, each clamped, then averaged ---
precise vec3 renderPixel(int x, int y, int aov) {
    int n = scene.image.z;
    if (aov != kAovNone) {
        // cli.md: debug outputs use the first sample only.
        precise vec2 s = samplePosition(0, 0, n);
        return traceSample(cameraRay(float(x) + s.x, float(y) + s.y), aov);
    }
    precise vec3 sum = vec3(0.0);
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            precise vec2 s = samplePosition(i, j, n);
            sum = sum + traceSample(cameraRay(float(x) + s.x, float(y) + s.y), kAovNone);
        }
    }
    return sum / float(n * n);
}

// The workgroup's rays (bvh.glsl raysCast), summed in shared memory so that the counter in
// device memory takes one atomic per workgroup rather than one per pixel.
shared uint workgroupRays;

// Adds n to the 64-bit count in two words: one add of n < 2^32 carries at most once.
void countRays(uint n) {
    uint before = atomicAdd(counter.rays.x, n);
    if (before + n < before) atomicAdd(counter.rays.y, 1u);
}

// One invocation per pixel of the tile; the image buffer holds the rows [z, w) of the band
// (layout.h TileConstants). No early return: every invocation must reach both barriers.
void main() {
    if (gl_LocalInvocationIndex == 0u) workgroupRays = 0u;
    barrier();
    ivec2 pixel = tile.origin.xy + ivec2(gl_GlobalInvocationID.xy);
    if (pixel.x < scene.image.x && pixel.y < tile.origin.w) {
        int index = (pixel.y - tile.origin.z) * scene.image.x + pixel.x;
        pixels[index] = vec4(renderPixel(pixel.x, pixel.y, scene.options.x), 1.0);
        atomicAdd(workgroupRays, raysCast);
    }
    barrier();
    if (gl_LocalInvocationIndex == 0u) countRays(workgroupRays);
}
