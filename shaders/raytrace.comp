// Mirrors host/reference/raytrace.cpp
#version 450
#extension GL_GOOGLE_include_directive : require

layout(local_size_x_id = 0, local_size_y_id = 1) in;  // workgroup size: specialization constants 0 and 1

#include "layout.h"

// The buffers, before the includes that read them (camera, intersect, bvh, shade).
layout(std140, set = 0, binding = kBindingScene) uniform SceneBlock { SceneUniforms scene; };
layout(std430, set = 0, binding = kBindingSpheres) readonly buffer SphereBuffer { Sphere spheres[]; };
layout(std430, set = 0, binding = kBindingPlanes) readonly buffer PlaneBuffer { Plane planes[]; };
layout(std430, set = 0, binding = kBindingTriangles) readonly buffer TriangleBuffer { Triangle triangles[]; };
layout(std430, set = 0, binding = kBindingMaterials) readonly buffer MaterialBuffer { Material materials[]; };
layout(std430, set = 0, binding = kBindingLights) readonly buffer LightBuffer { Light lights[]; };
layout(std430, set = 0, binding = kBindingImage) writeonly buffer ImageBuffer { vec4 pixels[]; };
layout(std430, set = 0, binding = kBindingBvhNodes) readonly buffer BvhNodeBuffer { BvhNode bvhNodes[]; };
layout(std430, set = 0, binding = kBindingBvhPrimitives) readonly buffer BvhPrimitiveBuffer { int bvhPrimitives[]; };
layout(std430, set = 0, binding = kBindingTriangleAttributes) readonly buffer TriangleAttributeBuffer { TriangleAttributes triangleAttributes[]; };
layout(std430, set = 0, binding = kBindingTextures) readonly buffer TextureBuffer { Texture textures[]; };
layout(std430, set = 0, binding = kBindingTexels) readonly buffer TexelBuffer { uint texels[]; };
layout(std430, set = 0, binding = kBindingRayCounter) buffer RayCounterBuffer { RayCounter counter; };
layout(push_constant) uniform TilePush { TileConstants tile; };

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
