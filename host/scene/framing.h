#pragma once
// What a model file rendered on its own lacks (cli.md: `umbra render model.obj`): a camera
// that frames it and lights that show it. README "Meshes" documents these defaults.
#include <string>
#include <vector>

#include "scene/scene.h"

namespace umbra {

struct Bounds {
    vec3 min{0.0f, 0.0f, 0.0f};
    vec3 max{0.0f, 0.0f, 0.0f};
};

// The axis-aligned box around every triangle vertex; the triangles must not be empty.
Bounds triangleBounds(const std::vector<Triangle>& triangles);

// A perspective camera, fov 45, 640x480, up +y, looking at the box's centre from the
// direction (0.4, 0.35, 1) (from +z, a little above and to the right) at the distance where
// the box's bounding sphere just fits the image's height: radius / sin(22.5 degrees).
Camera framingCamera(const Bounds& bounds);

// The default rig: a key point light (diffuse 0.8, specular 0.5, no attenuation) at the
// centre plus 3 bounding-sphere radii towards (0.6, 1.2, 1), above, in front and to the right;
// and a fill directional light from the left, direction (1, -0.25, -0.25), diffuse 0.25,
// no specular.
std::vector<Light> framingLights(const Bounds& bounds);

// Frames scene.triangles: the camera and lights above, ambient 0.1, a dark grey background,
// 4 samples, sRGB output. Throws InputError naming `fileName` when there is nothing to frame
// or the model is too large for a camera position in float.
void frameModel(Scene& scene, const std::string& fileName);

}  // namespace umbra
