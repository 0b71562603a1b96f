// PackedScene (DESIGN.md): what pack() puts where, so both backends read the same numbers.
#include <cmath>

#include <gtest/gtest.h>

#include "pack/pack.h"
#include "support/scene_builders.h"

namespace umbra {
namespace {

TEST(Pack, CameraBasisAndTangentOfHalfTheFieldOfView) {
    Scene scene;
    scene.camera.position = {0, 0, 5};
    scene.camera.target = {0, 0, 0};
    scene.camera.up = {0, 2, 0};  // need not be unit length
    scene.camera.fov = 90.0f;
    scene.camera.width = 320;
    scene.camera.height = 200;
    scene.samples = 9;
    const gpu::SceneUniforms u = pack(scene).uniforms;
    EXPECT_EQ(u.cameraForward, glm::vec4(0, 0, -1, 0));
    EXPECT_EQ(u.cameraRight, glm::vec4(1, 0, 0, 0));
    EXPECT_EQ(u.cameraUp, glm::vec4(0, 1, 0, 0));
    EXPECT_NEAR(u.cameraPosition.w, 1.0f, 1e-6f);  // tan 45°
    EXPECT_EQ(u.image, glm::ivec4(320, 200, 3, gpu::kProjectionPerspective));
}

TEST(Pack, OrthographicKeepsHalfTheHeight) {
    Scene scene;
    scene.camera.projection = Projection::Orthographic;
    scene.camera.orthoHeight = 6.0f;
    const gpu::SceneUniforms u = pack(scene).uniforms;
    EXPECT_EQ(u.cameraPosition.w, 3.0f);
    EXPECT_EQ(u.image.w, gpu::kProjectionOrthographic);
}

TEST(Pack, CountsBackgroundAmbientAndBias) {
    Scene scene;
    scene.background = {0.1f, 0.2f, 0.3f};
    scene.ambient = {0.4f, 0.5f, 0.6f};
    scene.shadowBias = 0.25f;
    scene.materials.push_back(test::material(vec3(1.0f)));
    scene.spheres.push_back({vec3(1, 2, 3), 4.0f, 0});
    scene.spheres.push_back({vec3(0.0f), 1.0f, 0});
    scene.planes.push_back({vec3(0.0f), vec3(0, 1, 0), 0});
    scene.lights.push_back(test::pointLight(vec3(0.0f)));
    const PackedScene packed = pack(scene);
    EXPECT_EQ(packed.uniforms.counts, glm::ivec4(2, 1, 0, 1));
    EXPECT_EQ(packed.uniforms.background, glm::vec4(0.1f, 0.2f, 0.3f, 0.0f));
    EXPECT_EQ(packed.uniforms.ambient, glm::vec4(0.4f, 0.5f, 0.6f, 0.25f));
    EXPECT_EQ(packed.spheres[0].centerRadius, glm::vec4(1, 2, 3, 4));
}

TEST(Pack, PlaneNormalsStayAsGivenAndLightDirectionsAreNormalized) {
    Scene scene;
    scene.planes.push_back({vec3(0.0f), vec3(0, 0, 3), 2});
    Light light = test::directionalLight({0, -4, 0});
    scene.lights.push_back(light);
    const PackedScene packed = pack(scene);
    EXPECT_EQ(packed.planes[0].normal, glm::vec4(0, 0, 3, 0));  // shading.md §2: n as given
    EXPECT_EQ(packed.planes[0].info.x, 2);
    EXPECT_EQ(packed.lights[0].direction, glm::vec4(0, -1, 0, 0));
    EXPECT_EQ(packed.lights[0].info.x, gpu::kLightDirectional);
}

TEST(Pack, SpotConesAreCosinesAndRangeZeroMeansNone) {
    Scene scene;
    Light spot = test::pointLight(vec3(0.0f));
    spot.type = LightType::Spot;
    spot.innerAngle = 60.0f;
    spot.outerAngle = 90.0f;
    spot.attenuation = {0.0f, 0.0f, 1.0f};
    scene.lights.push_back(spot);
    Light ranged = test::pointLight(vec3(0.0f));
    ranged.range = 7.0f;
    scene.lights.push_back(ranged);
    const PackedScene packed = pack(scene);
    EXPECT_NEAR(packed.lights[0].cone.x, 0.5f, 1e-6f);
    EXPECT_NEAR(packed.lights[0].cone.y, 0.0f, 1e-6f);
    EXPECT_EQ(packed.lights[0].attenuation, glm::vec4(0, 0, 1, 0));
    EXPECT_EQ(packed.lights[0].info.x, gpu::kLightSpot);
    EXPECT_EQ(packed.lights[1].attenuation, glm::vec4(1, 0, 0, 7));
}

TEST(Pack, MaterialsAndTriangles) {
    Scene scene;
    Material m = test::material({0.1f, 0.2f, 0.3f}, {0.4f, 0.5f, 0.6f}, 32.0f);
    m.ambient = {0.7f, 0.8f, 0.9f};
    m.emissive = {1.0f, 0.0f, 0.5f};
    m.model = ShadingModel::Blinn;
    scene.materials.push_back(m);
    scene.triangles.push_back({{vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)}, {}, 0});
    const std::array<vec3, 3> normals = {vec3(0, 0, 2), vec3(0, 1, 0), vec3(1, 0, 0)};
    scene.triangles.push_back({{vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)}, normals, 0});
    const PackedScene packed = pack(scene);
    EXPECT_EQ(packed.materials[0].specular, glm::vec4(0.4f, 0.5f, 0.6f, 32.0f));
    EXPECT_EQ(packed.materials[0].ambient, glm::vec4(0.7f, 0.8f, 0.9f, 0.0f));
    EXPECT_EQ(packed.materials[0].emissive, glm::vec4(1.0f, 0.0f, 0.5f, 0.0f));
    EXPECT_EQ(packed.materials[0].info.x, gpu::kModelBlinn);
    EXPECT_EQ(packed.triangles[0].vertex2, glm::vec4(0, 0, 1, 0));
    EXPECT_EQ(packed.triangles[0].info.y, 0);
    EXPECT_EQ(packed.triangles[1].info.y, 1);
    EXPECT_EQ(packed.triangles[1].normal0, glm::vec4(0, 0, 2, 0));  // normalized after
}

}  // namespace
}  // namespace umbra
