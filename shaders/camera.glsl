// Mirrors host/reference/camera.cpp
#ifndef UMBRA_CAMERA_GLSL
#define UMBRA_CAMERA_GLSL

#include "layout.h"
#include "intersect.glsl"  // Ray (host/reference/glsl.h in the C++)

// Reads the block `scene` that raytrace.comp declares.

// shading.md §1: sx = (i + 0.5) / n, sy = (j + 0.5) / n.
precise vec2 samplePosition(int i, int j, int samplesPerAxis) {
    precise float n = float(samplesPerAxis);
    return vec2((float(i) + 0.5) / n, (float(j) + 0.5) / n);
}

// shading.md §1: u, v on the image plane; perspective rays fan out from C, orthographic
// rays start on the plane and go along forward.
precise Ray cameraRay(float pixelX, float pixelY) {
    precise float width = float(scene.image.x);
    precise float height = float(scene.image.y);
    precise float aspect = width / height;
    precise float h = scene.cameraPosition.w;
    precise vec3 position = vec3(scene.cameraPosition);
    precise vec3 right = vec3(scene.cameraRight);
    precise vec3 up = vec3(scene.cameraUp);
    precise vec3 forward = vec3(scene.cameraForward);

    precise float u = (2.0 * pixelX / width - 1.0) * aspect * h;
    precise float v = (1.0 - 2.0 * pixelY / height) * h;

    precise Ray ray;
    if (scene.image.w == kProjectionOrthographic) {
        ray.origin = position + u * right + v * up;
        ray.direction = forward;
    } else {
        ray.origin = position;
        ray.direction = normalize(u * right + v * up + forward);
    }
    return ray;
}

#endif
