#pragma once
// Generated meshes of any size, for tests and benchmarks (so that no large model needs to
// be committed): a bumpy sphere with smooth vertex normals.
#include <vector>

#include <glm/vec3.hpp>

#include "scene/scene.h"

namespace umbra {

// An indexed triangle mesh: each corner indexes both `points` and `normals`.
struct IndexedMesh {
    std::vector<vec3> points;
    std::vector<vec3> normals;
    std::vector<glm::ivec3> triangles;  // counter-clockwise seen from outside
};

// The bumpy sphere of addBumpySphere, indexed (for umbra_bench_meshes, which writes it
// as OBJ).
IndexedMesh bumpySphere(int triangles, vec3 center, float radius);

// Appends about `triangles` triangles (rounded to whole rings of the grid) of a sphere of
// `radius` at `center` whose surface is displaced by a few octaves of bumps, with vertex
// normals, all with material `material`.
void addBumpySphere(Scene& scene, int triangles, vec3 center, float radius, int material);

}  // namespace umbra
