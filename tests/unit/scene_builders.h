#pragma once
// Small scenes for known-answer tests, built in code so each test shows every number.
#include "image/image.h"
#include "pack/pack.h"
#include "reference/raytrace.h"
#include "scene/scene.h"

namespace umbra::test {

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

// The plane z = 0 facing the camera of onePixelScene(), with material 0.
inline Plane facingPlane() { return Plane{vec3(0.0f), vec3(0.0f, 0.0f, 1.0f), 0}; }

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

inline Image render(const Scene& scene, Aov aov = Aov::None, unsigned threads = 0) {
    RenderSettings settings;
    settings.aov = aov;
    settings.threads = threads;
    return renderReference(pack(scene), settings);
}

inline vec3 renderOnePixel(const Scene& scene) { return render(scene).at(0, 0); }

}  // namespace umbra::test
