// Mirrors host/reference/shade.cpp
#ifndef UMBRA_SHADE_GLSL
#define UMBRA_SHADE_GLSL

#include "layout.h"
#include "bvh.glsl"
#include "intersect.glsl"

// Reads the scene through what raytrace.comp declares: `scene`, sceneHas and lightAt.

// --- shading.md §4, §7: how far shadow and secondary rays start off the surface, growing
// with |P| so that it stays above float32's error in P ---
precise float rayOffset(vec3 P) {
    precise vec3 magnitude = abs(P);
    return scene.ambient.w * max(1.0, max(magnitude.x, max(magnitude.y, magnitude.z)));
}

// --- shading.md §3: attenuation with the range window ---
precise float attenuation(Light light, float d) {
    precise vec3 k = vec3(light.attenuation);
    precise float range = light.attenuation.w;
    precise float window = 1.0;
    if (range > 0.0) {
        // (d / range)^4 by multiplication: pow() differs between the CPU and GPUs.
        precise float ratio = d / range;
        precise float ratio2 = ratio * ratio;
        window = clamp(1.0 - ratio2 * ratio2, 0.0, 1.0);
    }
    return window / (k.x + k.y * d + k.z * d * d);
}

// --- shading.md §3: spot cone ---
precise float spotFactor(Light light, vec3 L) {
    precise float cosInner = light.cone.x;
    precise float cosOuter = light.cone.y;
    precise float cd = dot(vec3(light.direction), -L);
    precise float s = clamp((cd - cosOuter) / max(0.001, cosInner - cosOuter), 0.0, 1.0);
    return s * s;
}

// --- shading.md §3: lit = E_M + A_L ⊗ A_M + Σ T_i ⊗ (att_i * spot_i * (diff_i + spec_i)),
// or D_M for an unlit material, with the material's terms at the surface (materialAtSurface).
// `shadow` is the sum over the lights of the mean of T_i's channels, a light behind the
// surface counting 0 (cli.md --aov shadow) ---
precise vec3 shade(Ray ray, Surface surface, Material material, out float shadow) {
    precise vec3 P = surface.position;
    precise vec3 N = surface.normal;
    precise vec3 V = -ray.direction;
    precise float shininess = material.specular.w;
    precise float offset = rayOffset(P);

    precise vec3 diffuseColor = vec3(material.diffuse);
    shadow = 0.0;
    if ((material.info.z & kMaterialUnlit) != 0) return diffuseColor;

    precise vec3 lit = vec3(material.emissive) + vec3(scene.ambient) * vec3(material.ambient);
    for (int i = 0; i < scene.counts.w; ++i) {
        Light light = lightAt(i);
        int type = light.info.x;

        precise vec3 L;
        precise float d = 0.0;
        precise float factor = 1.0;  // att_i * spot_i
        if (!sceneHas(kScenePositionalLights) ||
            (sceneHas(kSceneDirectionalLights) && type == kLightDirectional)) {
            L = -vec3(light.direction);
        } else {
            precise vec3 toLight = vec3(light.position) - P;
            d = length(toLight);
            L = toLight / d;
            factor = attenuation(light, d);
            if (sceneHas(kSceneSpotLights) && type == kLightSpot) {
                factor = factor * spotFactor(light, L);
            }
        }

        // §3: no light, and no specular, from behind the surface; §4: then no shadow test.
        precise float dStr = dot(L, N);
        if (!(dStr > 0.0)) continue;  // written so that NaN (a light at P) counts as behind

        // §4: the shadow ray leaves from P + Ng * o; point and spot lights are met up to
        // d - o, directional lights at any distance.
        precise Ray shadowRay = {P + surface.geometricNormal * offset, L};
        precise float tMax = type == kLightDirectional ? kInfinity : d - offset;
        precise vec3 through = transmittance(shadowRay, tMax);
        shadow = shadow + (through.x + through.y + through.z) / 3.0;
        if (through == vec3(0.0)) continue;

        precise vec3 diff = dStr * (vec3(light.diffuse) * diffuseColor);
        precise float sStr;
        if (sceneHas(kSceneBlinnMaterials) &&
            (!sceneHas(kScenePhongMaterials) || material.info.x == kModelBlinn)) {
            precise vec3 H = normalize(L + V);
            sStr = dot(N, H);
        } else {
            precise vec3 R = 2.0 * dStr * N - L;
            sStr = dot(V, R);
        }
        precise vec3 spec = vec3(0.0);
        if (sStr > 0.0) spec = pow(sStr, shininess) * (vec3(light.specular) * vec3(material.specular));

        lit = lit + through * (factor * (diff + spec));
    }
    return lit;
}

#endif
