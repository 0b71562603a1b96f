// Known answers for shading.md §2: t and normals of rays against each primitive.
#include <cmath>

#include <gtest/gtest.h>

#include "pack/pack.h"
#include "reference/bvh.h"
#include "reference/intersect.h"
#include "support/scene_builders.h"

namespace umbra {
namespace {

using reference::Hit;
using reference::Ray;
using reference::Surface;
using reference::vec2;

using test::expectVec;

gpu::Sphere unitSphere() { return {glm::vec4(0.0f, 0.0f, 0.0f, 1.0f), glm::ivec4(0)}; }

// The triangle (0,0,0), (1,0,0), (0,1,0): counter-clockwise seen from +z.
gpu::Triangle unitTriangle() {
    gpu::Triangle triangle{};
    triangle.vertex0 = glm::vec4(0.0f, 0.0f, 0.0f, 0.0f);
    triangle.vertex1 = glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
    triangle.vertex2 = glm::vec4(0.0f, 1.0f, 0.0f, 0.0f);
    return triangle;
}

// A scene of one primitive, to read its surface through hitSurface().
Surface surfaceOf(const Scene& scene, const Ray& ray) {
    const PackedScene packed = pack(scene);
    Hit hit;
    EXPECT_TRUE(reference::closestHit(packed, ray, 0.0f, hit));
    return reference::hitSurface(packed, ray, hit);
}

TEST(IntersectSphere, FrontHitIsTheNearerRoot) {
    float t = 0.0f;
    ASSERT_TRUE(reference::intersectSphere(unitSphere(), {{0, 0, 5}, {0, 0, -1}}, 0.0f, t));
    EXPECT_FLOAT_EQ(t, 4.0f);
}

TEST(IntersectSphere, FromInsideTheFartherRoot) {
    float t = 0.0f;
    ASSERT_TRUE(reference::intersectSphere(unitSphere(), {{0, 0, 0}, {0, 0, -1}}, 0.0f, t));
    EXPECT_FLOAT_EQ(t, 1.0f);
}

TEST(IntersectSphere, TMinBetweenTheRootsGivesTheFartherOne) {
    float t = 0.0f;
    ASSERT_TRUE(reference::intersectSphere(unitSphere(), {{0, 0, 5}, {0, 0, -1}}, 4.5f, t));
    EXPECT_FLOAT_EQ(t, 6.0f);
}

TEST(IntersectSphere, BehindTheRayMisses) {
    float t = 0.0f;
    EXPECT_FALSE(reference::intersectSphere(unitSphere(), {{0, 0, 5}, {0, 0, 1}}, 0.0f, t));
}

TEST(IntersectSphere, GrazingRayTouchesOnce) {
    float t = 0.0f;
    ASSERT_TRUE(reference::intersectSphere(unitSphere(), {{1, 0, 5}, {0, 0, -1}}, 0.0f, t));
    EXPECT_FLOAT_EQ(t, 5.0f);
}

TEST(IntersectSphere, PassingRayMisses) {
    float t = 0.0f;
    EXPECT_FALSE(
        reference::intersectSphere(unitSphere(), {{1.001f, 0, 5}, {0, 0, -1}}, 0.0f, t));
}

TEST(IntersectSphere, NormalPointsOutAtTheFront) {
    Scene scene;
    scene.materials.push_back(Material{});  // pack() reads every primitive's material
    scene.spheres.push_back({vec3(0.0f), 1.0f, 0});
    // From (3, 0, 0) towards the centre: P = (1, 0, 0), Ng = N = (1, 0, 0).
    const Surface surface = surfaceOf(scene, {{3, 0, 0}, {-1, 0, 0}});
    expectVec(surface.position, {1, 0, 0});
    expectVec(surface.geometricNormal, {1, 0, 0});
    expectVec(surface.normal, {1, 0, 0});
}

TEST(IntersectSphere, NormalFlipsInside) {
    Scene scene;
    scene.materials.push_back(Material{});  // pack() reads every primitive's material
    scene.spheres.push_back({vec3(0.0f), 2.0f, 0});
    // From the centre along +y: P = (0, 2, 0), outward (0, 1, 0) flipped to face the ray.
    const Surface surface = surfaceOf(scene, {{0, 0, 0}, {0, 1, 0}});
    expectVec(surface.position, {0, 2, 0});
    expectVec(surface.geometricNormal, {0, -1, 0});
    expectVec(surface.normal, {0, -1, 0});
}

TEST(IntersectPlane, SlantedRayHitsAtTheDistanceAlongTheRay) {
    const gpu::Plane plane{glm::vec4(0.0f), glm::vec4(0, 1, 0, 0), glm::ivec4(0)};
    const vec3 direction = glm::normalize(vec3(1, -1, 0));
    float t = 0.0f;
    ASSERT_TRUE(reference::intersectPlane(plane, {{0, 2, 0}, direction}, 0.0f, t));
    EXPECT_NEAR(t, 2.0f * std::sqrt(2.0f), 1e-6f);
}

TEST(IntersectPlane, ParallelRayMisses) {
    const gpu::Plane plane{glm::vec4(0.0f), glm::vec4(0, 1, 0, 0), glm::ivec4(0)};
    float t = 0.0f;
    EXPECT_FALSE(reference::intersectPlane(plane, {{0, 2, 0}, {1, 0, 0}}, 0.0f, t));
    // |D · n| = 5e-9 < 1e-8: counts as parallel.
    EXPECT_FALSE(reference::intersectPlane(plane, {{0, 1e-9f, 0}, {1, -5e-9f, 0}}, 0.0f, t));
}

TEST(IntersectPlane, PlaneBehindTheRayMisses) {
    const gpu::Plane plane{glm::vec4(0.0f), glm::vec4(0, 1, 0, 0), glm::ivec4(0)};
    float t = 0.0f;
    EXPECT_FALSE(reference::intersectPlane(plane, {{0, 2, 0}, {0, 1, 0}}, 0.0f, t));
}

TEST(IntersectPlane, BackSideIsLitFromBelow) {
    Scene scene;
    scene.materials.push_back(Material{});  // pack() reads every primitive's material
    scene.planes.push_back({vec3(0.0f), vec3(0.0f, 3.0f, 0.0f), 0});
    // From below the plane: t = 2, the normal (0, 1, 0) flipped to (0, -1, 0).
    const Surface surface = surfaceOf(scene, {{0, -2, 0}, {0, 1, 0}});
    expectVec(surface.position, {0, 0, 0});
    expectVec(surface.geometricNormal, {0, -1, 0});
    expectVec(surface.normal, {0, -1, 0});
}

TEST(IntersectTriangle, FrontHitGivesTAndBarycentrics) {
    float t = 0.0f;
    vec2 barycentrics(0.0f);
    ASSERT_TRUE(reference::intersectTriangle(unitTriangle(), {{0.25f, 0.5f, 1}, {0, 0, -1}},
                                             0.0f, t, barycentrics));
    EXPECT_FLOAT_EQ(t, 1.0f);
    EXPECT_FLOAT_EQ(barycentrics.x, 0.25f);
    EXPECT_FLOAT_EQ(barycentrics.y, 0.5f);
}

TEST(IntersectTriangle, EdgeCountsAsInside) {
    float t = 0.0f;
    vec2 barycentrics(0.0f);
    EXPECT_TRUE(reference::intersectTriangle(unitTriangle(), {{0.5f, 0.5f, 1}, {0, 0, -1}},
                                             0.0f, t, barycentrics));
    EXPECT_TRUE(reference::intersectTriangle(unitTriangle(), {{0.0f, 0.0f, 1}, {0, 0, -1}},
                                             0.0f, t, barycentrics));
}

TEST(IntersectTriangle, OutsideMisses) {
    float t = 0.0f;
    vec2 barycentrics(0.0f);
    EXPECT_FALSE(reference::intersectTriangle(unitTriangle(), {{0.6f, 0.6f, 1}, {0, 0, -1}},
                                              0.0f, t, barycentrics));
    EXPECT_FALSE(reference::intersectTriangle(unitTriangle(), {{-0.1f, 0.5f, 1}, {0, 0, -1}},
                                              0.0f, t, barycentrics));
}

TEST(IntersectTriangle, ParallelRayMisses) {
    float t = 0.0f;
    vec2 barycentrics(0.0f);
    EXPECT_FALSE(reference::intersectTriangle(unitTriangle(), {{-1, 0.2f, 0}, {1, 0, 0}}, 0.0f,
                                              t, barycentrics));
}

TEST(IntersectTriangle, BehindTheRayMisses) {
    float t = 0.0f;
    vec2 barycentrics(0.0f);
    EXPECT_FALSE(reference::intersectTriangle(unitTriangle(), {{0.2f, 0.2f, 1}, {0, 0, 1}},
                                              0.0f, t, barycentrics));
}

TEST(IntersectTriangle, BackFaceIsHitAndItsNormalFlips) {
    Scene scene;
    scene.materials.push_back(Material{});  // pack() reads every primitive's material
    scene.triangles.push_back({{vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)}, {}, 0});
    const Surface surface = surfaceOf(scene, {{0.2f, 0.2f, -1}, {0, 0, 1}});
    expectVec(surface.position, {0.2f, 0.2f, 0});
    expectVec(surface.geometricNormal, {0, 0, -1});
    expectVec(surface.normal, {0, 0, -1});
}

TEST(IntersectTriangle, VertexNormalsAreInterpolated) {
    Scene scene;
    scene.materials.push_back(Material{});  // pack() reads every primitive's material
    const std::array<vec3, 3> normals = {vec3(0, 0, 1), vec3(1, 0, 1), vec3(0, 1, 1)};
    scene.triangles.push_back({{vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)}, normals, 0});
    // b1 = 0.25, b2 = 0.5: N = normalize(0.25 n0 + 0.25 n1 + 0.5 n2) = normalize(0.25, 0.5, 1).
    const Surface surface = surfaceOf(scene, {{0.25f, 0.5f, 1}, {0, 0, -1}});
    expectVec(surface.normal, glm::normalize(vec3(0.25f, 0.5f, 1.0f)));
    expectVec(surface.geometricNormal, {0, 0, 1});
}

TEST(ClosestHit, NearestSurfaceWinsAndIdsCountSpheresPlanesTriangles) {
    Scene scene;
    scene.materials.push_back(Material{});  // pack() reads every primitive's material
    scene.spheres.push_back({vec3(0, 0, -10), 1.0f, 0});   // id 0, t = 9
    scene.planes.push_back({vec3(0, 0, -20), vec3(0, 0, 1), 0});  // id 1, t = 20
    scene.triangles.push_back({{vec3(-1, -1, -5), vec3(1, -1, -5), vec3(0, 1, -5)}, {}, 0});
    const PackedScene packed = pack(scene);
    Hit hit;
    ASSERT_TRUE(reference::closestHit(packed, {{0, 0, 0}, {0, 0, -1}}, 0.0f, hit));
    EXPECT_EQ(hit.primitive, 2);  // the triangle, at t = 5
    EXPECT_FLOAT_EQ(hit.t, 5.0f);
    ASSERT_TRUE(reference::closestHit(packed, {{0, 0, 0}, {0, 0, -1}}, 6.0f, hit));
    EXPECT_EQ(hit.primitive, 0);  // past the triangle: the sphere's front at t = 9
    EXPECT_FLOAT_EQ(hit.t, 9.0f);
    ASSERT_TRUE(reference::closestHit(packed, {{5, 0, 0}, {0, 0, -1}}, 0.0f, hit));
    EXPECT_EQ(hit.primitive, 1);  // beside the sphere and triangle: the plane at t = 20
    EXPECT_FLOAT_EQ(hit.t, 20.0f);
    EXPECT_FALSE(reference::closestHit(packed, {{0, 0, 0}, {0, 0, 1}}, 0.0f, hit));
    EXPECT_EQ(hit.primitive, gpu::kNoPrimitive);
}

TEST(ClosestHit, BruteForceFindsTheSameHits) {
    Scene scene;
    scene.materials.push_back(Material{});  // pack() reads every primitive's material
    scene.spheres.push_back({vec3(0, 0, -10), 1.0f, 0});
    scene.planes.push_back({vec3(0, 0, -20), vec3(0, 0, 1), 0});
    scene.triangles.push_back({{vec3(-1, -1, -5), vec3(1, -1, -5), vec3(0, 1, -5)}, {}, 0});
    const PackedScene packed = pack(scene);
    for (const Ray& ray : {Ray{{0, 0, 0}, {0, 0, -1}}, Ray{{5, 0, 0}, {0, 0, -1}},
                           Ray{{0, 0, 0}, {0, 0, 1}}}) {
        Hit bvh;
        Hit brute;
        EXPECT_EQ(reference::closestHit(packed, ray, 0.0f, bvh),
                  reference::closestHitBruteForce(packed, ray, 0.0f, brute));
        EXPECT_EQ(bvh.primitive, brute.primitive);
        if (brute.primitive != gpu::kNoPrimitive) {
            EXPECT_EQ(bvh.t, brute.t);
        }
    }
}

TEST(Transmittance, OnlyOpaqueHitsBeforeTMaxBlock) {
    Scene scene;
    scene.materials.push_back(Material{});  // pack() reads every primitive's material
    scene.spheres.push_back({vec3(0, 0, -4), 1.0f, 0});  // front at t = 3
    const PackedScene packed = pack(scene);
    const Ray ray = {{0, 0, 0}, {0, 0, -1}};
    EXPECT_EQ(reference::transmittance(packed, ray, 2.5f), vec3(1.0f));
    EXPECT_EQ(reference::transmittance(packed, ray, 3.0f), vec3(1.0f));  // t < tMax, strictly
    EXPECT_EQ(reference::transmittance(packed, ray, 3.5f), vec3(0.0f));
    EXPECT_EQ(reference::transmittance(packed, {{0, 0, 0}, {0, 0, 1}}, 100.0f), vec3(1.0f));
}

}  // namespace
}  // namespace umbra
