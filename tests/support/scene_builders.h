#pragma once
// Small scenes for known-answer tests, built in code so each test shows every number.
// (both_backends.h renders them.)
#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "base/errors.h"
#include "scene/scene.h"

namespace umbra::test {

// Each component within `eps` (known answers are computed in float by hand).
inline void expectVec(vec3 actual, vec3 expected, float eps = 1e-6f) {
    EXPECT_NEAR(actual.x, expected.x, eps);
    EXPECT_NEAR(actual.y, expected.y, eps);
    EXPECT_NEAR(actual.z, expected.z, eps);
}

// A 1x1 image whose one ray starts at (0, 0, 5) and goes along -z through the origin.
inline Scene onePixelScene() {
    Scene scene;
    scene.camera.position = {0.0f, 0.0f, 5.0f};
    scene.camera.target = {0.0f, 0.0f, 0.0f};
    scene.camera.width = 1;
    scene.camera.height = 1;
    return scene;
}

// A material with only the given colours (everything else black, shininess 1).
inline Material material(vec3 diffuse, vec3 specular = vec3(0.0f), float shininess = 1.0f) {
    Material m;
    m.ambient = vec3(0.0f);
    m.diffuse = diffuse;
    m.specular = specular;
    m.shininess = shininess;
    return m;
}

// A material that only glows: lit = E, with no ambient and whatever the lights.
inline Material glowing(vec3 emissive) {
    Material m = material(vec3(0.0f));
    m.emissive = emissive;
    return m;
}

// The message of the InputError that `load()` throws, checked to be one line; fails the
// test when it throws none.
template <typename Load>
std::string inputError(Load&& load) {
    try {
        load();
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        return message;
    }
    ADD_FAILURE() << "no error";
    return {};
}

// A 2x2 texture with codes 0 and 255 only, so that texels decode to exactly 0 and 1 (sRGB
// or linear): red, green in the top row (v near 0), blue, white below.
inline TextureImage fourColours() {
    TextureImage image;
    image.name = "four";
    image.width = 2;
    image.height = 2;
    image.rgba = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
    return image;
}

// The plane z = 0 facing the camera of onePixelScene(), with material 0.
inline Plane facingPlane() {
    return Plane{vec3(0.0f), vec3(0.0f, 0.0f, 1.0f), 0};
}

// Whether two points are within `tolerance` of each other, saying both when not.
inline ::testing::AssertionResult near(vec3 actual, vec3 expected, float tolerance = 1e-5f) {
    if (glm::length(actual - expected) <= tolerance) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "(" << actual.x << ", " << actual.y << ", " << actual.z << ") is not near ("
           << expected.x << ", " << expected.y << ", " << expected.z << ")";
}

// The unit normal of the counter-clockwise side.
inline vec3 faceNormal(const Triangle& t) {
    return glm::normalize(glm::cross(t.vertices[1] - t.vertices[0], t.vertices[2] - t.vertices[0]));
}

inline Light directionalLight(vec3 direction, vec3 diffuse = vec3(1.0f),
                              vec3 specular = vec3(1.0f)) {
    Light light;
    light.type = LightType::Directional;
    light.direction = direction;
    light.diffuse = diffuse;
    light.specular = specular;
    return light;
}

inline Light pointLight(vec3 position, vec3 diffuse = vec3(1.0f), vec3 specular = vec3(1.0f)) {
    Light light;
    light.type = LightType::Point;
    light.position = position;
    light.diffuse = diffuse;
    light.specular = specular;
    return light;
}

}  // namespace umbra::test
