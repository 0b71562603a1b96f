#pragma once
// Seeded random scenes for CPU-vs-GPU parity (DESIGN.md "Parity is checked on more than the
// final colour"): every primitive, material option, light type and output setting, in small
// images.
#include <cstdint>

#include "scene/scene.h"

namespace umbra::test {

// The same scene for the same seed on every platform and standard library. The scene is
// valid (scene-format.md) and a valid agreement scene (shading.md §6): no coincident surfaces,
// masked coverage clear of its cutoff at every corner, and, as tracing its ray trees shows
// (ray_trees.h), no sample that reaches the ray budget and no ray weight at the threshold.
Scene randomScene(std::uint32_t seed);

}  // namespace umbra::test
