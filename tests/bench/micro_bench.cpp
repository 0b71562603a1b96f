// Google Benchmark micro-benchmarks of the CPU side (README "Benchmarks"), built in the
// `bench` preset only: the BVH build, and single-ray traversal of the CPU reference
// (closest hit for camera rays, any hit for shadow rays) on the bumpy spheres of
// scenes/bench/. items_per_second is boxes built, or rays traced, per second.
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "bvh/bvh.h"
#include "pack/pack.h"
#include "reference/bvh.h"
#include "reference/camera.h"
#include "scene/procedural_mesh.h"

namespace {

using namespace umbra;

// The bumpy sphere of scenes/bench/bumpy-*.json (camera, lights), without the floor, at
// 320x180 so that setting up costs little.
Scene bumpyScene(int triangles) {
    Scene scene;
    scene.camera.position = {0.0f, 0.6f, 3.2f};
    scene.camera.target = {0.0f, 0.0f, 0.0f};
    scene.camera.width = 320;
    scene.camera.height = 180;
    scene.materials.emplace_back();
    addBumpySphere(scene, triangles, vec3(0.0f), 1.0f, 0);
    for (const vec3 position : {vec3(4, 5, 6), vec3(-5, 3, 2)}) {
        Light light;
        light.position = position;
        scene.lights.push_back(light);
    }
    return scene;
}

std::vector<Box> triangleBoxes(const Scene& scene) {
    std::vector<Box> boxes;
    for (const Triangle& t : scene.triangles) {
        const vec3 lower = glm::min(t.vertices[0], glm::min(t.vertices[1], t.vertices[2]));
        const vec3 upper = glm::max(t.vertices[0], glm::max(t.vertices[1], t.vertices[2]));
        boxes.push_back({lower, upper});
    }
    return boxes;
}

void BM_BvhBuild(benchmark::State& state) {
    const std::vector<Box> boxes = triangleBoxes(bumpyScene(int(state.range(0))));
    const unsigned threads = unsigned(state.range(1));
    for (auto _ : state) benchmark::DoNotOptimize(buildBvh(boxes, threads));
    state.SetItemsProcessed(state.iterations() * std::int64_t(boxes.size()));
}
BENCHMARK(BM_BvhBuild)
    ->ArgsProduct({{10'000, 100'000, 1'000'000}, {1, 0}})
    ->ArgNames({"triangles", "threads"})
    ->UseRealTime()  // the builder's other threads: CPU time would count the caller only
    ->Unit(benchmark::kMillisecond);

// One camera ray per pixel centre.
std::vector<reference::Ray> cameraRays(const PackedScene& packed) {
    std::vector<reference::Ray> rays;
    for (int y = 0; y < packed.height(); ++y) {
        for (int x = 0; x < packed.width(); ++x) {
            rays.push_back(reference::cameraRay(packed.uniforms, float(x) + 0.5f, float(y) + 0.5f));
        }
    }
    return rays;
}

// The traversal benchmarks run on the bumpy spheres of the bench scenes.
void onBumpyMeshes(benchmark::internal::Benchmark* b) {
    b->Arg(10'000)->Arg(100'000)->Arg(1'000'000)->ArgName("triangles")->Unit(benchmark::kMillisecond);
}

void BM_ClosestHit(benchmark::State& state) {
    const PackedScene packed = pack(bumpyScene(int(state.range(0))));
    const std::vector<reference::Ray> rays = cameraRays(packed);
    for (auto _ : state) {
        for (const reference::Ray& ray : rays) {
            reference::Hit hit;
            benchmark::DoNotOptimize(reference::closestHit(packed, ray, 0.0f, hit));
        }
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(rays.size()));
}
BENCHMARK(BM_ClosestHit)->Apply(onBumpyMeshes);

// Shadow rays from every camera ray's hit towards each light in front of it, as shade()
// casts them (shading.md §4); some are blocked by the bumps, most reach the light.
void BM_Occluded(benchmark::State& state) {
    const PackedScene packed = pack(bumpyScene(int(state.range(0))));
    struct ShadowRay {
        reference::Ray ray;
        float tMax;
    };
    std::vector<ShadowRay> shadowRays;
    for (const reference::Ray& ray : cameraRays(packed)) {
        reference::Hit hit;
        if (!reference::closestHit(packed, ray, 0.0f, hit)) continue;
        const reference::Surface surface = reference::hitSurface(packed, ray, hit);
        for (const gpu::Light& light : packed.lights) {
            const vec3 toLight = vec3(light.position) - surface.position;
            const float d = glm::length(toLight);
            const vec3 L = toLight / d;
            if (!(glm::dot(L, surface.normal) > 0.0f)) continue;
            const float bias = packed.uniforms.ambient.w;
            shadowRays.push_back(
                {{surface.position + surface.geometricNormal * bias, L}, d - bias});
        }
    }
    for (auto _ : state) {
        for (const ShadowRay& shadow : shadowRays) {
            benchmark::DoNotOptimize(reference::transmittance(packed, shadow.ray, shadow.tMax));
        }
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(shadowRays.size()));
}
BENCHMARK(BM_Occluded)->Apply(onBumpyMeshes);

}  // namespace

BENCHMARK_MAIN();
