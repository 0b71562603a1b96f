#pragma once
// One test body for both backends (DESIGN.md "One test body runs for both backends"), and
// the renders that the tests share.
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "backend/backend.h"
#include "pack/pack.h"
#include "reference/raytrace.h"
#include "support/scene_builders.h"
#include "vulkan/vulkan_renderer.h"

namespace umbra::test {

enum class BackendKind { Cpu, Gpu };

// One Vulkan renderer per test process (creating one compiles the shader), with the
// validation layer always on: any message fails the render, so the test (DESIGN.md).
inline VulkanRenderer& sharedRenderer() {
    static VulkanRenderer renderer([] {
        GpuOptions options;
        options.validation = true;
        return options;
    }());
    return renderer;
}

// A CPU reference of `threads` threads (0: every core).
inline std::unique_ptr<Backend> cpuReference(unsigned threads = 0) {
    return std::make_unique<ReferenceRenderer>(threads);
}

inline Image render(const PackedScene& packed, Aov aov = Aov::None,
                    BackendKind kind = BackendKind::Cpu, unsigned threads = 0,
                    RenderStats* stats = nullptr) {
    RenderSettings settings;
    settings.aov = aov;
    if (kind == BackendKind::Gpu) return sharedRenderer().render(packed, settings, stats);
    return cpuReference(threads)->render(packed, settings, stats);
}

inline Image render(const Scene& scene, Aov aov = Aov::None, BackendKind kind = BackendKind::Cpu,
                    unsigned threads = 0) {
    return render(pack(scene), aov, kind, threads);
}

class BothBackends : public ::testing::TestWithParam<BackendKind> {
protected:
    Image render(const Scene& scene, Aov aov = Aov::None) const {
        return test::render(scene, aov, GetParam());
    }
    vec3 renderOnePixel(const Scene& scene) const { return render(scene).at(0, 0); }
};

inline std::string backendName(const ::testing::TestParamInfo<BackendKind>& info) {
    return info.param == BackendKind::Gpu ? "Gpu" : "Cpu";
}

#define UMBRA_ON_BOTH_BACKENDS(suite)                                                        \
    INSTANTIATE_TEST_SUITE_P(                                                                \
        , suite,                                                                             \
        ::testing::Values(::umbra::test::BackendKind::Cpu, ::umbra::test::BackendKind::Gpu), \
        ::umbra::test::backendName)

}  // namespace umbra::test
