#include "scene/framing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "base/errors.h"

namespace umbra {
namespace {

constexpr double kFov = 45.0;  // degrees, vertical
const glm::dvec3 kCameraDirection = glm::normalize(glm::dvec3(0.4, 0.35, 1.0));
const glm::dvec3 kKeyDirection = glm::normalize(glm::dvec3(0.6, 1.2, 1.0));
constexpr double kKeyDistance = 3.0;  // bounding-sphere radii from the centre

struct BoundingSphere {
    glm::dvec3 centre;
    double radius;
};

// The bounding sphere of the box, in double so that a huge box does not overflow. A flat
// or point-like model still gets a radius that float positions can tell from its centre.
BoundingSphere boundingSphere(const Bounds& bounds) {
    const glm::dvec3 low(bounds.min);
    const glm::dvec3 high(bounds.max);
    const glm::dvec3 centre = 0.5 * (low + high);
    const glm::dvec3 magnitude = glm::abs(centre);
    const double size = std::max({magnitude.x, magnitude.y, magnitude.z, 1.0});
    return {centre, std::max(0.5 * glm::length(high - low), 1e-5 * size)};
}

bool inFloatRange(const glm::dvec3& v) {
    constexpr double kMax = std::numeric_limits<float>::max();
    return std::fabs(v.x) <= kMax && std::fabs(v.y) <= kMax && std::fabs(v.z) <= kMax;
}

}  // namespace

Bounds triangleBounds(const std::vector<Triangle>& triangles) {
    Bounds bounds{triangles.at(0).vertices[0], triangles.at(0).vertices[0]};
    for (const Triangle& triangle : triangles) {
        for (const vec3& vertex : triangle.vertices) {
            bounds.min = glm::min(bounds.min, vertex);
            bounds.max = glm::max(bounds.max, vertex);
        }
    }
    return bounds;
}

Camera framingCamera(const Bounds& bounds) {
    const BoundingSphere sphere = boundingSphere(bounds);
    // The sphere touches the top and bottom of the view; 4:3 leaves room at the sides.
    const double distance = sphere.radius / std::sin(glm::radians(kFov / 2.0));
    Camera camera;
    camera.position = vec3(sphere.centre + distance * kCameraDirection);
    camera.target = vec3(sphere.centre);
    camera.up = {0.0f, 1.0f, 0.0f};
    camera.fov = static_cast<float>(kFov);
    camera.width = 640;
    camera.height = 480;
    return camera;
}

std::vector<Light> framingLights(const Bounds& bounds) {
    const BoundingSphere sphere = boundingSphere(bounds);
    Light key;
    key.type = LightType::Point;
    key.position = vec3(sphere.centre + kKeyDistance * sphere.radius * kKeyDirection);
    key.diffuse = vec3(0.8f);
    key.specular = vec3(0.5f);
    Light fill;
    fill.type = LightType::Directional;
    fill.direction = {1.0f, -0.25f, -0.25f};
    fill.diffuse = vec3(0.25f);
    fill.specular = vec3(0.0f);
    return {key, fill};
}

void frameModel(Scene& scene, const std::string& fileName) {
    if (scene.triangles.empty()) throw InputError(fileName + ": has no faces to render");
    const Bounds bounds = triangleBounds(scene.triangles);
    const BoundingSphere sphere = boundingSphere(bounds);
    // The camera and the key light are the farthest points from the centre.
    const double reach = std::max(1.0 / std::sin(glm::radians(kFov / 2.0)), kKeyDistance);
    if (!inFloatRange(glm::abs(sphere.centre) + reach * sphere.radius)) {
        throw InputError(fileName + ": the model is too large to frame in float coordinates");
    }
    scene.camera = framingCamera(bounds);
    scene.lights = framingLights(bounds);
    scene.ambient = vec3(0.1f);
    scene.background = vec3(0.05f);  // dark grey: 63 of 255 in sRGB
    scene.samples = 4;
    scene.encoding = Encoding::Srgb;
}

}  // namespace umbra
