#include "backend/backend.h"

#include <chrono>
#include <utility>

#include "base/errors.h"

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

namespace {

constexpr std::pair<Aov, const char*> kOutputNames[] = {
    {Aov::None, "color"},         {Aov::Depth, "depth"},   {Aov::Normal, "normal"},
    {Aov::Primitive, "primitive"}, {Aov::Shadow, "shadow"},
};

}  // namespace

std::string outputName(Aov aov) {
    for (const auto& [each, name] : kOutputNames) {
        if (each == aov) return name;
    }
    return "color";
}

std::optional<Aov> aovNamed(std::string_view name) {
    for (const auto& [aov, each] : kOutputNames) {
        if (each == name) return aov;
    }
    return std::nullopt;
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

std::string regionText(const Region& region) {
    return std::to_string(region.x) + "," + std::to_string(region.y) + "," +
           std::to_string(region.width) + "," + std::to_string(region.height);
}

Region regionOf(const PackedScene& scene, const RenderSettings& settings) {
    const Region whole{0, 0, scene.width(), scene.height()};
    if (!settings.region) return whole;
    const Region& region = *settings.region;
    if (!regionInside(region, whole.width, whole.height)) {
        throw InputError("--region " + regionText(region) + ": not a rectangle inside the " +
                         std::to_string(whole.width) + "x" + std::to_string(whole.height) +
                         " image");
    }
    return region;
}

Image Backend::render(const PackedScene& scene, const RenderSettings& settings,
                      RenderStats* stats) {
    RenderStats own;
    RenderStats& out = stats ? *stats : own;
    out = RenderStats{};
    regionOf(scene, settings);  // refuses a bad region before the backend starts
    const auto start = std::chrono::steady_clock::now();
    Image image = renderImage(scene, settings, out);
    out.total = {std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                 Clock::Host};
    return image;
}

}  // namespace umbra
