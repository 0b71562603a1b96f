#pragma once
// Seeded random scenes for CPU-vs-GPU parity (DESIGN.md "Parity is checked on more than the
// final colour"): every primitive, material option and light type, in small images.
#include <cstdint>

#include "scene/scene.h"

namespace umbra::test {

// The same scene for the same seed on every platform and standard library. The scene is
// valid (scene-format.md) and a valid test scene (shading.md §2: no coincident surfaces).
Scene randomScene(std::uint32_t seed);

}  // namespace umbra::test
