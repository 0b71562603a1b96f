#pragma once
// Generated meshes of any size, for tests and benchmarks (so that no large model needs to
// be committed): a bumpy sphere with smooth vertex normals.
#include "scene/scene.h"

namespace umbra {

// Appends about `triangles` triangles (rounded to whole rings of the grid) of a sphere of
// `radius` at `center` whose surface is displaced by a few octaves of bumps, with vertex
// normals, all with material `material`.
void addBumpySphere(Scene& scene, int triangles, vec3 center, float radius, int material);

}  // namespace umbra
