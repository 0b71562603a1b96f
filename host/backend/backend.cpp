#include "backend/backend.h"

#include <chrono>

namespace umbra {

int aovConstant(Aov aov) {
    switch (aov) {
        case Aov::None:
            return gpu::kAovNone;
        case Aov::Depth:
            return gpu::kAovDepth;
        case Aov::Normal:
            return gpu::kAovNormal;
        case Aov::Primitive:
            return gpu::kAovPrimitive;
        case Aov::Shadow:
            return gpu::kAovShadow;
    }
    return gpu::kAovNone;
}

ImageKind imageKindOf(Aov aov) {
    switch (aov) {
        case Aov::None:
            return ImageKind::Color;
        case Aov::Depth:
            return ImageKind::Depth;
        case Aov::Normal:
            return ImageKind::Normal;
        case Aov::Primitive:
            return ImageKind::Primitive;
        case Aov::Shadow:
            return ImageKind::Shadow;
    }
    return ImageKind::Color;
}

std::string clockName(Clock clock) {
    switch (clock) {
        case Clock::None:
            return "none";
        case Clock::Device:
            return "GPU timestamps";
        case Clock::Host:
            return "host wall clock";
    }
    return "none";
}

Image Backend::render(const PackedScene& scene, const RenderSettings& settings,
                      RenderStats* stats) {
    RenderStats own;
    RenderStats& out = stats ? *stats : own;
    out = RenderStats{};
    const auto start = std::chrono::steady_clock::now();
    Image image = renderImage(scene, settings, out);
    out.total = {std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                 Clock::Host};
    return image;
}

}  // namespace umbra
