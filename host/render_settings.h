#pragma once
// What a backend is asked to render, besides the scene: the same for the CPU reference and
// the Vulkan backend (DESIGN.md "Backends").
#include <functional>

#include "image/image.h"
#include "shaders/layout.h"

namespace umbra {

// Debug outputs of cli.md `--aov`, or the lit colour.
enum class Aov { None, Depth, Normal, Primitive, Shadow };

struct RenderSettings {
    Aov aov = Aov::None;
    unsigned threads = 0;  // CPU reference: 0 = every core
    // Called now and then from the calling thread with the share of the image done, 0..1.
    std::function<void(double)> progress;
};

// The gpu::kAov* constant of the shaders.
inline int aovConstant(Aov aov) {
    switch (aov) {
        case Aov::None: return gpu::kAovNone;
        case Aov::Depth: return gpu::kAovDepth;
        case Aov::Normal: return gpu::kAovNormal;
        case Aov::Primitive: return gpu::kAovPrimitive;
        case Aov::Shadow: return gpu::kAovShadow;
    }
    return gpu::kAovNone;
}

// What the pixels of that output mean.
inline ImageKind imageKindOf(Aov aov) {
    switch (aov) {
        case Aov::None: return ImageKind::Color;
        case Aov::Depth: return ImageKind::Depth;
        case Aov::Normal: return ImageKind::Normal;
        case Aov::Primitive: return ImageKind::Primitive;
        case Aov::Shadow: return ImageKind::Shadow;
    }
    return ImageKind::Color;
}

}  // namespace umbra
