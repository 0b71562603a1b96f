#pragma once
// The ray trees of a scene's samples (shading.md §7), traced as the CPU reference traces
// them but without shading, for two things that shading.md §6 says make a scene invalid for
// agreement: a sample that reaches the secondary-ray budget, and a ray weight within 1e-4
// (relative) of the 1/256 threshold.
#include "pack/pack.h"

namespace umbra::test {

struct RayTreeExtremes {
    // The most secondary rays one sample traces, counted past the budget (up to one past it).
    int mostSecondaryRays = 0;
    // The least |w / (1/256) - 1| over every child ray that a hit considers, traced or not,
    // w the largest channel of the child's weight.
    float nearestWeightToThreshold = 1.0f;
};

RayTreeExtremes rayTreeExtremes(const PackedScene& scene);

// Whether neither of the two is there: fewer than 64 secondary rays in every sample, and
// every weight more than 1e-4 from the threshold.
bool decidable(const RayTreeExtremes& extremes);

}  // namespace umbra::test
