// host/scene/procedural_mesh: the generated meshes of the tests and of scenes/bench/.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "scene/procedural_mesh.h"

namespace umbra {
namespace {

// README "Benchmarks": a rings x 2 rings grid makes 4 rings^2 triangles, rings =
// round(sqrt(N / 4)): 50, 158 and 500 rings.
TEST(BumpySphere, TriangleCountsOfTheBenchScenes) {
    EXPECT_EQ(bumpySphere(10'000, vec3(0.0f), 1.0f).triangles.size(), 10'000u);
    EXPECT_EQ(bumpySphere(100'000, vec3(0.0f), 1.0f).triangles.size(), 4u * 158 * 158);
    EXPECT_EQ(bumpySphere(1'000'000, vec3(0.0f), 1.0f).triangles.size(), 1'000'000u);
}

TEST(BumpySphere, AddBumpySphereAppendsTheIndexedMeshWithUnitNormals) {
    const IndexedMesh mesh = bumpySphere(400, vec3(1, 2, 3), 2.0f);
    EXPECT_EQ(mesh.points.size(), mesh.normals.size());
    Scene scene;
    addBumpySphere(scene, 400, vec3(1, 2, 3), 2.0f, 7);
    ASSERT_EQ(scene.triangles.size(), mesh.triangles.size());
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        const Triangle& triangle = scene.triangles[i];
        ASSERT_TRUE(triangle.normals.has_value());
        EXPECT_EQ(triangle.material, 7);
        for (int corner = 0; corner < 3; ++corner) {
            const int index = mesh.triangles[i][corner];
            EXPECT_EQ(triangle.vertices[corner], mesh.points[index]);
            EXPECT_EQ((*triangle.normals)[corner], mesh.normals[index]);
            EXPECT_NEAR(glm::length(mesh.normals[index]), 1.0f, 1e-5f);
            // Within the bumps' reach of the sphere: 1 +- (0.08 + 0.03) radii.
            const float distance = glm::length(mesh.points[index] - vec3(1, 2, 3));
            EXPECT_LE(std::abs(distance - 2.0f), 2.0f * 0.11f + 1e-5f);
        }
    }
}

}  // namespace
}  // namespace umbra
