// Mirrors shaders/shade.glsl
#include "reference/shade.h"

#include "pack/pack.h"
#include "reference/bvh.h"

namespace umbra::reference {

// --- shading.md §4, §7: how far shadow and secondary rays start off the surface, growing
// with |P| so that it stays above float32's error in P ---
float rayOffset(const PackedScene& scene, vec3 P) {
    const vec3 magnitude = abs(P);
    return scene.uniforms.ambient.w *
           max(1.0f, max(magnitude.x, max(magnitude.y, magnitude.z)));
}

// --- shading.md §3: attenuation with the range window ---
float attenuation(const Light& light, float d) {
    const vec3 k = vec3(light.attenuation);
    const float range = light.attenuation.w;
    float window = 1.0f;
    if (range > 0.0f) {
        // (d / range)^4 by multiplication: pow() differs between the CPU and GPUs.
        const float ratio = d / range;
        const float ratio2 = ratio * ratio;
        window = clamp(1.0f - ratio2 * ratio2, 0.0f, 1.0f);
    }
    return window / (k.x + k.y * d + k.z * d * d);
}

// --- shading.md §3: spot cone ---
float spotFactor(const Light& light, vec3 L) {
    const float cosInner = light.cone.x;
    const float cosOuter = light.cone.y;
    const float cd = dot(vec3(light.direction), -L);
    const float s = clamp((cd - cosOuter) / max(0.001f, cosInner - cosOuter), 0.0f, 1.0f);
    return s * s;
}

// --- shading.md §3: lit = E_M + A_L ⊗ A_M + Σ T_i ⊗ (att_i * spot_i * (diff_i + spec_i)),
// or D_M for an unlit material, with the material's terms at the surface (materialAtSurface).
// `shadow` is the sum over the lights of the mean of T_i's channels, a light behind the
// surface counting 0 (cli.md --aov shadow) ---
vec3 shade(const PackedScene& scene, const Ray& ray, const Surface& surface,
           const Material& material, float& shadow) {
    const vec3 P = surface.position;
    const vec3 N = surface.normal;
    const vec3 V = -ray.direction;
    const float shininess = material.specular.w;
    const float offset = rayOffset(scene, P);

    const vec3 diffuseColor = vec3(material.diffuse);
    shadow = 0.0f;
    if ((material.info.z & gpu::kMaterialUnlit) != 0) return diffuseColor;

    vec3 lit = vec3(material.emissive) + vec3(scene.uniforms.ambient) * vec3(material.ambient);
    for (int i = 0; i < scene.uniforms.counts.w; ++i) {
        const Light light = scene.lights[i];
        const int type = light.info.x;

        vec3 L;
        float d = 0.0f;
        float factor = 1.0f;  // att_i * spot_i
        if (type == gpu::kLightDirectional) {
            L = -vec3(light.direction);
        } else {
            const vec3 toLight = vec3(light.position) - P;
            d = length(toLight);
            L = toLight / d;
            factor = attenuation(light, d);
            if (type == gpu::kLightSpot) factor = factor * spotFactor(light, L);
        }

        // §3: no light, and no specular, from behind the surface; §4: then no shadow test.
        const float dStr = dot(L, N);
        if (!(dStr > 0.0f)) continue;  // written so that NaN (a light at P) counts as behind

        // §4: the shadow ray leaves from P + Ng * o; point and spot lights are met up to
        // d - o, directional lights at any distance.
        const Ray shadowRay = {P + surface.geometricNormal * offset, L};
        const float tMax = type == gpu::kLightDirectional ? gpu::kInfinity : d - offset;
        const vec3 through = transmittance(scene, shadowRay, tMax);
        shadow = shadow + (through.x + through.y + through.z) / 3.0f;
        if (through == vec3(0.0f)) continue;

        const vec3 diff = dStr * (vec3(light.diffuse) * diffuseColor);
        float sStr;
        if (material.info.x == gpu::kModelBlinn) {
            const vec3 H = normalize(L + V);
            sStr = dot(N, H);
        } else {
            const vec3 R = 2.0f * dStr * N - L;
            sStr = dot(V, R);
        }
        vec3 spec = vec3(0.0f);
        if (sStr > 0.0f)
            spec = pow(sStr, shininess) * (vec3(light.specular) * vec3(material.specular));

        lit = lit + through * (factor * (diff + spec));
    }
    return lit;
}

}  // namespace umbra::reference
