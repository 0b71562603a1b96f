#pragma once
// Mirrors shaders/camera.glsl: shading.md §1.
#include "reference/glsl.h"

namespace umbra::reference {

// The ray through image position (x + sx, y + sy); row 0 at the top.
Ray cameraRay(const SceneUniforms& scene, float pixelX, float pixelY);

// The sample position inside a pixel: sample (i, j) of the n x n grid.
vec2 samplePosition(int i, int j, int samplesPerAxis);

}  // namespace umbra::reference
