// Mirrors shaders/camera.glsl
#include "reference/camera.h"

namespace umbra::reference {

// shading.md §1: sx = (i + 0.5) / n, sy = (j + 0.5) / n.
vec2 samplePosition(int i, int j, int samplesPerAxis) {
    const float n = float(samplesPerAxis);
    return vec2((float(i) + 0.5f) / n, (float(j) + 0.5f) / n);
}

// shading.md §1: u, v on the image plane; perspective rays fan out from C, orthographic
// rays start on the plane and go along forward.
Ray cameraRay(const SceneUniforms& scene, float pixelX, float pixelY) {
    const float width = float(scene.image.x);
    const float height = float(scene.image.y);
    const float aspect = width / height;
    const float h = scene.cameraPosition.w;
    const vec3 position = vec3(scene.cameraPosition);
    const vec3 right = vec3(scene.cameraRight);
    const vec3 up = vec3(scene.cameraUp);
    const vec3 forward = vec3(scene.cameraForward);

    const float u = (2.0f * pixelX / width - 1.0f) * aspect * h;
    const float v = (1.0f - 2.0f * pixelY / height) * h;

    Ray ray;
    if (scene.image.w == gpu::kProjectionOrthographic) {
        ray.origin = position + u * right + v * up;
        ray.direction = forward;
    } else {
        ray.origin = position;
        ray.direction = normalize(u * right + v * up + forward);
    }
    return ray;
}

}  // namespace umbra::reference
