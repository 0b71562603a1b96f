// A measurement, not a test: the BVH's build time and the render time of generated meshes
// of N triangles at 1280x720 with 2 point lights (primary + shadow rays), on the CPU
// reference and on the Vulkan device. Usage: umbra_mesh_bench [TRIANGLES ...]
// (`umbra bench` supersedes this when it lands.)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "pack/pack.h"
#include "reference/bvh.h"
#include "reference/camera.h"
#include "reference/raytrace.h"
#include "scene/procedural_mesh.h"
#include "vulkan/vulkan_renderer.h"

namespace {

using namespace umbra;

Scene meshScene(int triangles) {
    Scene scene;
    scene.camera.position = {0.0f, 0.6f, 3.2f};
    scene.camera.target = {0.0f, 0.0f, 0.0f};
    scene.camera.width = 1280;
    scene.camera.height = 720;
    scene.ambient = vec3(0.1f);
    Material material;
    material.diffuse = {0.7f, 0.5f, 0.3f};
    material.ambient = material.diffuse;
    material.specular = vec3(0.5f);
    material.shininess = 40.0f;
    scene.materials.push_back(material);
    addBumpySphere(scene, triangles, vec3(0.0f), 1.0f, 0);
    for (const vec3 position : {vec3(4, 5, 6), vec3(-5, 3, 2)}) {
        Light light;
        light.position = position;
        scene.lights.push_back(light);
    }
    return scene;
}

// Primary rays plus the shadow rays that shading casts (one per light in front of the hit).
double raysCast(const PackedScene& packed) {
    std::size_t rays = 0;
    for (int y = 0; y < packed.height(); ++y) {
        for (int x = 0; x < packed.width(); ++x) {
            const reference::Ray ray =
                reference::cameraRay(packed.uniforms, float(x) + 0.5f, float(y) + 0.5f);
            ++rays;
            reference::Hit hit;
            if (!reference::closestHit(packed, ray, 0.0f, hit)) continue;
            const reference::Surface surface = reference::hitSurface(packed, ray, hit);
            for (const gpu::Light& light : packed.lights) {
                const vec3 L = glm::normalize(vec3(light.position) - surface.position);
                if (glm::dot(L, surface.normal) > 0.0f) ++rays;
            }
        }
    }
    return double(rays);
}

double seconds(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<int> sizes;
    for (int i = 1; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
    if (sizes.empty()) sizes = {10000, 100000, 1000000};

    GpuOptions options;
    VulkanRenderer gpu(options);
    std::printf("device: %s\n", gpu.device().name.c_str());
    std::printf("%9s %9s %7s %6s %8s | %10s %8s | %10s %10s %8s\n", "triangles", "build s",
                "nodes", "depth", "SAH", "cpu ms", "Mrays/s", "gpu ms", "shader ms", "Mrays/s");
    for (int size : sizes) {
        const Scene scene = meshScene(size);
        const PackedScene packed = pack(scene);
        const double rays = raysCast(packed);

        auto start = std::chrono::steady_clock::now();
        renderReference(packed, {});
        const double cpu = seconds(start);

        gpu.render(packed, {});  // warm-up: first-touch costs of the device
        start = std::chrono::steady_clock::now();
        gpu.render(packed, {});
        const double whole = seconds(start);
        const double shader = gpu.lastTimings().shader;

        std::printf("%9zu %9.3f %7d %6d %8.2f | %10.1f %8.2f | %10.1f %10.1f %8.2f\n",
                    scene.triangles.size(), packed.bvhStats.buildSeconds, packed.bvhStats.nodes,
                    packed.bvhStats.depth, packed.bvhStats.sahCost, cpu * 1e3, rays / cpu / 1e6,
                    whole * 1e3, shader * 1e3, rays / shader / 1e6);
    }
    return 0;
}
