#include "random_scene.h"

#include <array>
#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "pack/pack.h"
#include "ray_trees.h"

namespace umbra::test {

namespace {

// std::mt19937's output is fixed by the standard; its distributions are not, so the
// mapping to floats is our own.
class Random {
public:
    explicit Random(std::uint32_t seed) : engine_(seed) {}

    float unit() { return static_cast<float>(engine_() >> 8) * 0x1p-24f; }  // [0, 1)
    float between(float lo, float hi) { return lo + (hi - lo) * unit(); }
    int below(int n) { return static_cast<int>(unit() * static_cast<float>(n)); }
    int between(int lo, int hi) { return lo + below(hi - lo + 1); }  // inclusive
    bool chance(float p) { return unit() < p; }

    vec3 inBox(float extent) {
        const float x = between(-extent, extent);
        const float y = between(-extent, extent);
        return {x, y, between(-extent, extent)};
    }
    vec3 colour(float hi = 1.0f) {
        const float r = between(0.0f, hi);
        const float g = between(0.0f, hi);
        return {r, g, between(0.0f, hi)};
    }
    // A direction, uniform enough: a point in the unit ball, rejected near the centre.
    vec3 direction() {
        for (;;) {
            const vec3 v = inBox(1.0f);
            const float length = glm::length(v);
            if (length > 0.1f && length <= 1.0f) return v / length;
        }
    }

private:
    std::mt19937 engine_;
};

Material randomMaterial(Random& random) {
    static constexpr std::array<float, 5> kShininess = {0.0f, 1.0f, 5.0f, 30.0f, 200.0f};
    Material m;
    m.diffuse = random.colour();
    m.ambient = random.chance(0.5f) ? m.diffuse : random.colour();
    m.specular = random.chance(0.3f) ? vec3(0.0f) : random.colour();
    m.shininess = kShininess[static_cast<std::size_t>(random.below(5))];
    if (random.chance(0.3f)) m.model = ShadingModel::Blinn;
    if (random.chance(0.2f)) m.emissive = random.colour(0.5f);
    return m;
}

Light randomLight(Random& random) {
    Light light;
    light.type = static_cast<LightType>(random.below(3));
    light.position = random.inBox(6.0f);
    // Spots point roughly at the content, or they would light nothing.
    light.direction = light.type == LightType::Spot
                          ? glm::normalize(-light.position) + 0.3f * random.direction()
                          : random.direction();
    light.diffuse = random.colour(1.5f);
    light.specular = random.colour();
    switch (random.below(3)) {
        case 0:
            break;  // the default [1, 0, 0]
        case 1:
            light.attenuation = {0.0f, 0.0f, 1.0f};
            light.diffuse *= 20.0f;
            break;
        default:
            light.attenuation = {random.between(0.2f, 1.0f), random.between(0.0f, 0.3f),
                                 random.between(0.0f, 0.05f)};
    }
    if (random.chance(0.3f)) light.range = random.between(3.0f, 15.0f);
    // scene-format.md: 0 <= inner <= outer <= 90.
    light.outerAngle = random.between(5.0f, 90.0f);
    light.innerAngle =
        random.chance(0.2f) ? light.outerAngle : random.between(0.0f, light.outerAngle);
    return light;
}

Triangle randomTriangle(Random& random, int materials) {
    const float size = random.chance(0.2f) ? 8.0f : 1.5f;
    const vec3 centre = random.inBox(2.5f);
    Triangle triangle;
    for (vec3& v : triangle.vertices) v = centre + size * random.direction();
    triangle.material = random.below(materials);
    const vec3 face = glm::cross(triangle.vertices[1] - triangle.vertices[0],
                                 triangle.vertices[2] - triangle.vertices[0]);
    if (random.chance(0.5f) && glm::length(face) > 1e-3f) {
        // Unit-ish vertex normals near the face normal (the shading normal is normalized).
        const vec3 n = glm::normalize(face);
        std::array<vec3, 3> normals;
        for (vec3& normal : normals) {
            const vec3 tilted = glm::normalize(n + 0.4f * random.direction());
            normal = random.between(0.8f, 1.2f) * tilted;
        }
        triangle.normals = normals;
    }
    return triangle;
}

vec3 forwardOf(const Camera& camera) {
    return glm::normalize(camera.target - camera.position);
}

Camera randomCamera(Random& random, const Sphere& first) {
    Camera camera;
    camera.width = 48;
    camera.height = 36;
    camera.fov = random.between(30.0f, 70.0f);
    if (random.chance(0.2f)) {
        camera.projection = Projection::Orthographic;
        camera.orthoHeight = random.between(4.0f, 10.0f);
    }
    if (random.chance(0.1f)) {
        // Inside the first sphere: the rays that start inside it see its back (§2).
        camera.position = first.center + 0.5f * first.radius * random.direction();
        camera.target = camera.position + random.direction();
    } else {
        camera.target = random.inBox(0.5f);
        const float distance = random.between(6.0f, 12.0f);
        camera.position = camera.target + distance * random.direction();
    }
    // scene-format.md: up never parallel to the view; keep it well away.
    const vec3 forward = forwardOf(camera);
    do camera.up = random.direction();
    while (std::abs(glm::dot(camera.up, forward)) > 0.9f);
    return camera;
}

// --- shading.md v2: drawn after the whole v1 scene, so that every seed keeps its v1 scene ---

// shading.md §6: a masked coverage this close to its cutoff is not a valid agreement scene.
constexpr float kCutoffMargin = 0.05f;

bool clearOfCutoff(float coverage, float cutoff) {
    return std::abs(coverage - cutoff) > kCutoffMargin;
}

// Reflection and transmission (§7), coverage and sides (§2a), unlit (§3).
void addOptics(Random& random, Material& m) {
    if (random.chance(0.35f)) m.reflective = random.colour();
    if (random.chance(0.3f)) {
        // scene-format.md: reflective + transmissive <= 1 in every channel.
        m.transmissive = (vec3(1.0f) - m.reflective.value_or(vec3(0.0f))) * random.colour();
        m.thin = random.chance(0.3f);
    }
    m.ior = random.between(1.1f, 2.0f);
    if ((m.reflective || m.transmissive != vec3(0.0f)) && random.chance(0.5f)) {
        m.fresnel = true;
        if (random.chance(0.4f)) m.reflective.reset();  // F0 from ior
    }
    // alpha is drawn for opaque materials too, which must ignore it.
    m.alpha = random.unit();
    switch (random.below(4)) {
        case 0:
            m.alphaMode = AlphaMode::Mask;
            m.alphaCutoff = random.between(0.1f, 0.9f);
            while (!clearOfCutoff(m.alpha, m.alphaCutoff)) m.alpha = random.unit();
            break;
        case 1:
            // Away from 1, or the blending ray's weight 1 - alpha could be near 1/256 (§6).
            m.alphaMode = AlphaMode::Blend;
            m.alpha = random.between(0.1f, 0.9f);
            break;
        default:
            break;  // opaque
    }
    m.doubleSided = !random.chance(0.3f);  // only triangles have a back
    m.unlit = random.chance(0.1f);
}

// Vertex alphas (shading.md §2a). On a masked triangle each corner's coverage is clear of
// the cutoff, so that the coverage is never near it over an area: where the corners lie on
// both sides, the cutoff crosses the triangle along a line, an edge like its own three
// (which shading.md §6 allows for).
void addVertexAlphas(Random& random, Triangle& triangle, const Material& material) {
    const bool masked = material.alphaMode == AlphaMode::Mask;
    std::array<float, 3> alphas;
    for (float& a : alphas) {
        do a = random.unit();
        while (masked && !clearOfCutoff(material.alpha * a, material.alphaCutoff));
    }
    triangle.alphas = alphas;
}

void addVersion2(Random& random, Scene& scene) {
    scene.maxDepth = random.between(0, kMaxDepth);
    scene.exposure = random.between(-2.0f, 2.0f);
    scene.toneMap = static_cast<ToneMap>(random.below(5));
    for (Material& m : scene.materials) addOptics(random, m);
    for (Triangle& triangle : scene.triangles) {
        if (random.chance(0.3f))
            addVertexAlphas(random, triangle, scene.materials[triangle.material]);
    }
}

// The v1 scene with v2 parts that leave it a valid agreement scene (shading.md §6): drawn
// again while some sample's ray tree reaches the ray budget or has a weight at the
// threshold, which only tracing can tell. After a few tries the scene stays v1.
Scene withVersion2(Random& random, const Scene& v1) {
    constexpr int kTries = 8;
    for (int i = 0; i < kTries; ++i) {
        Scene scene = v1;
        addVersion2(random, scene);
        if (decidable(rayTreeExtremes(pack(scene)))) return scene;
    }
    return v1;
}

}  // namespace

Scene randomScene(std::uint32_t seed) {
    Random random(seed);
    Scene scene;
    scene.background = random.colour(0.4f);
    scene.ambient = random.colour(0.3f);
    static constexpr std::array<int, 4> kSamples = {1, 1, 4, 9};
    scene.samples = kSamples[static_cast<std::size_t>(random.below(4))];

    const int materials = random.between(1, 6);
    for (int i = 0; i < materials; ++i) scene.materials.push_back(randomMaterial(random));
    const int lights = random.between(0, 4);
    for (int i = 0; i < lights; ++i) scene.lights.push_back(randomLight(random));

    const int spheres = random.between(1, 8);
    for (int i = 0; i < spheres; ++i) {
        // Centres in a small box, so spheres often overlap.
        scene.spheres.push_back(
            {random.inBox(2.5f), random.between(0.3f, 1.8f), random.below(materials)});
    }
    scene.camera = randomCamera(random, scene.spheres[0]);

    const int planes = random.between(0, 2);
    for (int i = 0; i < planes; ++i) {
        // Either side towards the camera, so some are seen from the back: mostly through the
        // content, sometimes behind the camera, only casting shadows; often with its horizon in
        // view (the ray offset grows with |P|, shading.md §4, so far hits agree too).
        const vec3 normal = random.direction();
        const float along =
            random.chance(0.2f) ? -random.between(13.0f, 16.0f) : random.between(-0.5f, 4.0f);
        scene.planes.push_back({scene.camera.target + along * forwardOf(scene.camera), normal,
                                random.below(materials)});
    }
    const int triangles = random.between(0, 12);
    for (int i = 0; i < triangles; ++i)
        scene.triangles.push_back(randomTriangle(random, materials));

    // One seed in five stays a v1 scene (shading.md §7: it renders as in v1).
    return random.chance(0.8f) ? withVersion2(random, scene) : scene;
}

}  // namespace umbra::test
