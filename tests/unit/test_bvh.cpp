// The BVH (host/bvh, host/reference/bvh.cpp, shaders/bvh.glsl) finds exactly what testing
// every primitive finds: the same closest primitive at the same t, the same shadow
// transmittance.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <span>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/vector_relational.hpp>

#include "bvh/bvh.h"
#include "reference/bvh.h"
#include "scene/procedural_mesh.h"
#include "support/both_backends.h"

namespace umbra {
namespace {

using reference::Hit;
using reference::Ray;

class Random {
public:
    explicit Random(std::uint32_t seed) : engine_(seed) {}
    float uniform(float low, float high) {
        return low + (high - low) * float(engine_() >> 8) * 0x1p-24f;
    }
    vec3 inBox(vec3 lower, vec3 upper) {
        return {uniform(lower.x, upper.x), uniform(lower.y, upper.y), uniform(lower.z, upper.z)};
    }
    vec3 direction() {
        for (;;) {
            const vec3 v = inBox(vec3(-1.0f), vec3(1.0f));
            if (glm::dot(v, v) > 1e-4f && glm::dot(v, v) <= 1.0f) return glm::normalize(v);
        }
    }

private:
    std::mt19937 engine_;
};

Scene sceneWithMaterial() {
    Scene scene;
    scene.materials.push_back(test::material(vec3(0.8f)));
    return scene;
}

// `rays` random rays starting inside and outside `[lower, upper]` (half each): the BVH and
// brute force agree on the closest hit, and on occlusion up to a random distance. Ties (two
// primitives at the same t) may pick either: at most `tieShare` of the rays may have one.
void expectBvhMatchesBruteForce(const Scene& scene, vec3 lower, vec3 upper, int rays,
                                double tieShare = 0.01, double hitShare = 0.25) {
    const PackedScene packed = pack(scene);
    ASSERT_LE(packed.bvhStats.stackNeed, gpu::kBvhStackSize);
    Random random(1234);
    const vec3 size = upper - lower;
    int hits = 0;
    int ties = 0;
    for (int i = 0; i < rays; ++i) {
        const bool inside = i % 2 == 0;
        const vec3 origin = inside ? random.inBox(lower, upper)
                                   : random.inBox(lower - 2.0f * size, upper + 2.0f * size);
        // From outside, aim at a point of the box, so that most rays hit something.
        const vec3 direction =
            inside ? random.direction() : glm::normalize(random.inBox(lower, upper) - origin);
        const Ray ray = {origin, direction};
        Hit bvh;
        Hit brute;
        const bool bvhHit = reference::closestHit(packed, ray, 0.0f, bvh);
        ASSERT_EQ(bvhHit, reference::closestHitBruteForce(packed, ray, 0.0f, brute)) << "ray " << i;
        if (bvhHit) {
            ++hits;
            ASSERT_EQ(bvh.t, brute.t) << "ray " << i;
            // Equal t on two primitives is unspecified (shading.md §2): a tie, not an error.
            if (bvh.primitive != brute.primitive) ++ties;
        }
        const float tMax = random.uniform(0.0f, 3.0f * glm::length(size));
        // The same surfaces in another order: their product may round differently.
        const vec3 through = reference::transmittance(packed, ray, tMax);
        const vec3 bruteThrough = reference::transmittanceBruteForce(packed, ray, tMax);
        ASSERT_NEAR(through.x, bruteThrough.x, 1e-6f) << "ray " << i;
        ASSERT_NEAR(through.y, bruteThrough.y, 1e-6f) << "ray " << i;
        ASSERT_NEAR(through.z, bruteThrough.z, 1e-6f) << "ray " << i;
    }
    EXPECT_GT(hits, hitShare * rays) << "too few rays hit anything to test much";
    EXPECT_LE(ties, tieShare * rays);
}

bool contains(const Box& outer, const Box& inner) {
    return glm::all(glm::lessThanEqual(outer.lower, inner.lower)) &&
           glm::all(glm::lessThanEqual(inner.upper, outer.upper));
}

Box childBox(const gpu::BvhNode& node, int c) {
    return {{node.lowerX[c], node.lowerY[c], node.lowerZ[c]},
            {node.upperX[c], node.upperY[c], node.upperZ[c]}};
}

// What a walk of the 4-wide tree found.
struct Shape {
    int nodes = 0;
    int leaves = 0;
    int children = 0;  // of all nodes, inner and leaves
    int largestLeaf = 0;
    int depth = 0;
    int nextEntry = 0;  // the leaf order's entries met so far
};

// Walks node `index` (reached at `depth`) depth-first, slot by slot, as shaders/layout.h
// describes the tree, checking each node on the way: nodes are met in index order (depth
// first), children fill the first slots and the rest are kBvhEmptyChild behind boxes of
// +infinity, a node has fewer than kBvhWidth children only if all are leaves (the collapse
// opens inner children while there is room), leaves cover the leaf order in order, and each
// child's box contains its subtree: its children's boxes, or its primitives' boxes.
void walk(const Bvh& bvh, std::span<const Box> boxes, int index, int depth, Shape& shape) {
    ASSERT_EQ(index, shape.nodes) << "nodes are not in depth-first order";
    ++shape.nodes;
    const gpu::BvhNode& node = bvh.nodes[index];
    int children = 0;
    while (children < gpu::kBvhWidth && node.children[children] != gpu::kBvhEmptyChild) {
        ++children;
    }
    ASSERT_GE(children, index == 0 ? 1 : 2) << "node " << index;
    shape.children += children;
    bool hasInnerChild = false;
    for (int c = 0; c < gpu::kBvhWidth; ++c) {
        const int child = node.children[c];
        const Box box = childBox(node, c);
        if (c >= children) {
            EXPECT_EQ(child, gpu::kBvhEmptyChild) << "node " << index << " child " << c;
            EXPECT_TRUE(glm::all(glm::equal(box.lower, vec3(INFINITY))) &&
                        glm::all(glm::equal(box.upper, vec3(INFINITY))))
                << "node " << index << " child " << c;
        } else if (child >= 0) {
            hasInnerChild = true;
            ASSERT_LT(child, static_cast<int>(bvh.nodes.size()));
            const gpu::BvhNode& inner = bvh.nodes[child];
            for (int g = 0; g < gpu::kBvhWidth && inner.children[g] != gpu::kBvhEmptyChild; ++g) {
                EXPECT_TRUE(contains(box, childBox(inner, g)))
                    << "node " << index << " child " << c << " grandchild " << g;
            }
            walk(bvh, boxes, child, depth + 1, shape);
        } else {
            const int first = ~child >> gpu::kBvhLeafCountBits;
            const int count = ~child & gpu::kBvhLeafCountMask;
            EXPECT_GE(count, 1);
            EXPECT_LE(count, gpu::kBvhMaxLeafSize);
            ASSERT_EQ(first, shape.nextEntry) << "leaves out of order, or overlapping";
            for (int i = first; i < first + count; ++i) {
                EXPECT_TRUE(contains(box, boxes[bvh.order[static_cast<std::size_t>(i)]]))
                    << "node " << index << " child " << c << " primitive entry " << i;
            }
            shape.nextEntry = first + count;
            ++shape.leaves;
            shape.largestLeaf = std::max(shape.largestLeaf, count);
            shape.depth = std::max(shape.depth, depth + 1);
        }
    }
    if (children < gpu::kBvhWidth) {
        EXPECT_FALSE(hasInnerChild) << "node " << index;
    }
}

// `boxes` as buildBvh's input: a 4-wide tree whose every primitive sits in exactly one leaf.
void expectWellFormed(std::span<const Box> boxes) {
    const Bvh bvh = buildBvh(boxes);
    ASSERT_FALSE(bvh.nodes.empty());
    ASSERT_EQ(bvh.order.size(), boxes.size());
    std::set<std::uint32_t> seen(bvh.order.begin(), bvh.order.end());
    EXPECT_EQ(seen.size(), boxes.size());
    EXPECT_LT(*seen.rbegin(), boxes.size());
    Shape shape;
    walk(bvh, boxes, 0, 0, shape);
    EXPECT_EQ(shape.nextEntry, static_cast<int>(boxes.size()));
    // Every node was reached exactly once: in index order, and as many as there are.
    EXPECT_EQ(shape.nodes, static_cast<int>(bvh.nodes.size()));
    // Every node but the root is a child once, every leaf once.
    EXPECT_EQ(shape.children, shape.nodes - 1 + shape.leaves);
    // The binary tree's leaves - 1 inner nodes, each 4-wide node taking the place of up to
    // three of them.
    if (shape.leaves > 1) {
        EXPECT_LE(shape.nodes, shape.leaves - 1);
        EXPECT_GE(3 * shape.nodes, shape.leaves - 1);
    }
    EXPECT_EQ(bvh.stats.nodes, shape.nodes);
    EXPECT_EQ(bvh.stats.leaves, shape.leaves);
    EXPECT_EQ(bvh.stats.largestLeaf, shape.largestLeaf);
    EXPECT_EQ(bvh.stats.depth, shape.depth);
    EXPECT_LE(bvh.stats.stackNeed, gpu::kBvhStackSize);
    EXPECT_GE(bvh.stats.stackNeed, 1);
    EXPECT_GT(bvh.stats.sahCost, 0.0);
}

std::vector<Box> primitiveBoxes(const Scene& scene) {
    std::vector<Box> boxes;
    for (const Sphere& sphere : scene.spheres) {
        boxes.push_back({sphere.center - vec3(sphere.radius), sphere.center + vec3(sphere.radius)});
    }
    for (const Triangle& triangle : scene.triangles) {
        const vec3* v = triangle.vertices;
        boxes.push_back(
            {glm::min(v[0], glm::min(v[1], v[2])), glm::max(v[0], glm::max(v[1], v[2]))});
    }
    return boxes;
}

TEST(BvhBuild, FourWideTreeHoldsEveryPrimitiveInExactlyOneLeaf) {
    Scene scene = sceneWithMaterial();
    addBumpySphere(scene, 5000, vec3(0.0f), 1.0f, 0);
    for (int i = 0; i < 20; ++i) scene.spheres.push_back({vec3(float(i), 2, 0), 0.3f, 0});
    expectWellFormed(primitiveBoxes(scene));

    const PackedScene packed = pack(scene);
    const std::size_t primitives = scene.triangles.size() + scene.spheres.size();
    ASSERT_EQ(packed.bvhPrimitives.size(), primitives);
    std::set<int> seen(packed.bvhPrimitives.begin(), packed.bvhPrimitives.end());
    EXPECT_EQ(seen.size(), primitives);
    EXPECT_EQ(packed.bvhStats.nodes, static_cast<int>(packed.bvhNodes.size()));
    EXPECT_LE(packed.bvhStats.largestLeaf, 8);
    // About log4 of 5000 / 8 levels: the binary tree's depth halved by the collapse.
    EXPECT_LT(packed.bvhStats.depth, 20);
}

TEST(BvhBuild, FourWideTreesOfEverySmallSize) {
    // From one primitive (a root with one leaf) up through the sizes where nodes first fill.
    Random random(5);
    std::vector<Box> boxes;
    for (int n = 1; n <= 80; ++n) {
        const vec3 lower = random.inBox(vec3(-5.0f), vec3(5.0f));
        boxes.push_back({lower, lower + random.inBox(vec3(0.0f), vec3(1.0f))});
        SCOPED_TRACE(n);
        expectWellFormed(boxes);
    }
}

TEST(BvhBuild, FourWideTreeOfCoincidentAndRandomBoxes) {
    Random random(9);
    std::vector<Box> boxes;
    for (int i = 0; i < 300; ++i) boxes.push_back({vec3(1.0f), vec3(1.0f)});  // one point
    for (int i = 0; i < 3000; ++i) {
        const vec3 lower = random.inBox(vec3(-50.0f), vec3(50.0f));
        boxes.push_back({lower, lower + random.inBox(vec3(0.0f), vec3(3.0f))});
    }
    expectWellFormed(boxes);
}

// The shader's leafPrimitive relies on it: without spheres, entry i of the list is the first
// triangle's id (after the planes) plus i, so the shader need not read the list.
TEST(BvhBuild, TrianglesAreStoredInLeafOrder) {
    Scene scene = sceneWithMaterial();
    addBumpySphere(scene, 2000, vec3(0.0f), 1.0f, 0);
    const PackedScene packed = pack(scene);
    for (std::size_t i = 0; i < packed.bvhPrimitives.size(); ++i) {
        EXPECT_EQ(packed.bvhPrimitives[i], static_cast<int>(i));  // no spheres, no planes
    }
    scene.planes.push_back({vec3(0, -2, 0), vec3(0, 1, 0), 0});
    scene.planes.push_back({vec3(0, 2, 0), vec3(0, -1, 0), 0});
    const PackedScene withPlanes = pack(scene);
    ASSERT_EQ(withPlanes.bvhPrimitives.size(), scene.triangles.size());
    for (std::size_t i = 0; i < withPlanes.bvhPrimitives.size(); ++i) {
        EXPECT_EQ(withPlanes.bvhPrimitives[i], 2 + static_cast<int>(i));
    }
}

TEST(BvhBuild, PathologicalSpacingStaysWithinTheStack) {
    // Triangles at exponentially growing distances: the SAH would peel them off one by one.
    Scene scene = sceneWithMaterial();
    for (int i = 0; i < 2000; ++i) {
        const float x = std::ldexp(1.0f, i / 20 - 40) * (1.0f + float(i % 20));
        scene.triangles.push_back({{vec3(x, 0, 0), vec3(x, 1e-3f, 0), vec3(x, 0, 1e-3f)}, {}, 0});
    }
    const PackedScene packed = pack(scene);
    EXPECT_LE(packed.bvhStats.stackNeed, gpu::kBvhStackSize);
    expectWellFormed(primitiveBoxes(scene));
}

TEST(BvhTraversal, BumpySphereFromInsideAndOutside) {
    Scene scene = sceneWithMaterial();
    addBumpySphere(scene, 4000, vec3(0.0f), 1.0f, 0);
    expectBvhMatchesBruteForce(scene, vec3(-1.2f), vec3(1.2f), 100000);
}

TEST(BvhTraversal, HundredThousandTriangles) {
    // 100k triangles × rays is brute force's cost: 4000 rays keep this test to seconds.
    Scene scene = sceneWithMaterial();
    addBumpySphere(scene, 100000, vec3(0.0f), 1.0f, 0);
    ASSERT_GE(scene.triangles.size(), 99000u);
    expectBvhMatchesBruteForce(scene, vec3(-1.2f), vec3(1.2f), 4000);
}

TEST(BvhTraversal, SpheresTrianglesAndPlanesMixed) {
    Scene scene = sceneWithMaterial();
    Random random(7);
    for (int i = 0; i < 300; ++i) {
        scene.spheres.push_back(
            {random.inBox(vec3(-5.0f), vec3(5.0f)), random.uniform(0.05f, 0.8f), 0});
        const vec3 a = random.inBox(vec3(-5.0f), vec3(5.0f));
        scene.triangles.push_back({{a, a + random.inBox(vec3(-1.0f), vec3(1.0f)),
                                    a + random.inBox(vec3(-1.0f), vec3(1.0f))},
                                   {},
                                   0});
    }
    scene.planes.push_back({vec3(0, -6, 0), vec3(0, 1, 0), 0});
    expectBvhMatchesBruteForce(scene, vec3(-5.0f), vec3(5.0f), 100000);
}

// shading.md §2a and §4 inside traversal: single-sided triangles, masked-out surfaces and
// surfaces that let light through, among opaque ones.
TEST(BvhTraversal, CulledMaskedAndTranslucentSurfaces) {
    Scene scene = sceneWithMaterial();  // 0: opaque
    Material singleSided = test::material(vec3(0.8f));
    singleSided.doubleSided = false;
    scene.materials.push_back(singleSided);  // 1
    Material maskedOut = test::material(vec3(0.8f));
    maskedOut.alphaMode = AlphaMode::Mask;
    maskedOut.alpha = 0.3f;  // below the cutoff 0.5: never hit
    scene.materials.push_back(maskedOut);  // 2
    Material pane = test::material(vec3(0.8f));
    pane.alphaMode = AlphaMode::Blend;
    pane.alpha = 0.5f;
    pane.transmissive = vec3(0.9f, 0.5f, 0.1f);
    scene.materials.push_back(pane);  // 3
    Material glass = test::material(vec3(0.8f));
    glass.transmissive = vec3(0.8f);
    scene.materials.push_back(glass);  // 4
    Random random(11);
    for (int i = 0; i < 300; ++i) {
        const int material = i % 5;
        scene.spheres.push_back({random.inBox(vec3(-5.0f), vec3(5.0f)),
                                 random.uniform(0.05f, 0.8f), material});
        const vec3 a = random.inBox(vec3(-5.0f), vec3(5.0f));
        scene.triangles.push_back({{a, a + random.inBox(vec3(-1.0f), vec3(1.0f)),
                                    a + random.inBox(vec3(-1.0f), vec3(1.0f))},
                                   {},
                                   material});
    }
    scene.planes.push_back({vec3(0, -6, 0), vec3(0, 1, 0), 3});
    expectBvhMatchesBruteForce(scene, vec3(-5.0f), vec3(5.0f), 50000);
}

// A tree that is one leaf still has an inner root (layout.h: the leaf its only child, the
// other slots empty), which both traversals enter.
TEST(BvhTraversal, TreesOfOneLeaf) {
    // One sphere; three coincident ones (no split can separate them).
    for (int spheres : {1, 3}) {
        Scene scene = sceneWithMaterial();
        for (int i = 0; i < spheres; ++i) scene.spheres.push_back({vec3(0.2f), 0.4f, 0});
        const PackedScene packed = pack(scene);
        ASSERT_EQ(packed.bvhNodes.size(), 1u) << spheres << " spheres";
        EXPECT_EQ(packed.bvhNodes[0].children.x, ~(0 << gpu::kBvhLeafCountBits | spheres));
        for (int c = 1; c < gpu::kBvhWidth; ++c) {
            EXPECT_EQ(packed.bvhNodes[0].children[c], gpu::kBvhEmptyChild);
        }
        expectBvhMatchesBruteForce(scene, vec3(-0.2f), vec3(0.6f), 4000, /*tieShare=*/1.0,
                                   /*hitShare=*/0.1);
    }
}

TEST(BvhTraversal, DegenerateTriangles) {
    Scene scene = sceneWithMaterial();
    Random random(11);
    for (int i = 0; i < 500; ++i) {
        const vec3 a = random.inBox(vec3(-2.0f), vec3(2.0f));
        const vec3 b = random.inBox(vec3(-2.0f), vec3(2.0f));
        scene.triangles.push_back({{a, a, b}, {}, 0});               // repeated vertex
        scene.triangles.push_back({{a, 0.5f * (a + b), b}, {}, 0});  // zero area, a line
        scene.triangles.push_back({{a, a, a}, {}, 0});               // a point
        scene.triangles.push_back({{a, b, random.inBox(vec3(-2.0f), vec3(2.0f))}, {}, 0});
    }
    expectBvhMatchesBruteForce(scene, vec3(-2.0f), vec3(2.0f), 100000);
}

TEST(BvhTraversal, EveryPrimitiveInOnePoint) {
    Scene scene = sceneWithMaterial();
    for (int i = 0; i < 200; ++i) {
        scene.triangles.push_back({{vec3(1, 1, 1), vec3(1, 1, 1), vec3(1, 1, 1)}, {}, 0});
        scene.spheres.push_back({vec3(1, 1, 1), 0.5f, 0});
    }
    // Every hit is a tie between 200 coincident spheres.
    expectBvhMatchesBruteForce(scene, vec3(0.0f), vec3(2.0f), 20000, /*tieShare=*/1.0,
                               /*hitShare=*/0.1);
    EXPECT_LE(pack(scene).bvhStats.stackNeed, gpu::kBvhStackSize);
}

TEST(BvhTraversal, HugeAndTinyCoordinates) {
    // Not smaller: shading.md §2's absolute determinant bound (1e-12) makes triangles with
    // edges under about 1e-6 miss every ray, on both paths alike.
    for (const float scale : {1e6f, 1e-3f}) {
        Scene scene = sceneWithMaterial();
        addBumpySphere(scene, 3000, vec3(3.0f * scale), scale, 0);
        scene.spheres.push_back({vec3(2.0f * scale), 0.5f * scale, 0});
        expectBvhMatchesBruteForce(scene, vec3(2.2f * scale), vec3(3.8f * scale), 50000);
    }
}

// The real models of scenes/models, as their scenes place them.
class RealModel : public ::testing::TestWithParam<const char*> {};

TEST_P(RealModel, BvhMatchesBruteForce) {
    const Scene scene = loadScene(std::string(UMBRA_SOURCE_DIR) + "/scenes/" + GetParam());
    ASSERT_FALSE(scene.triangles.empty());
    Box box = {vec3(INFINITY), vec3(-INFINITY)};
    for (const Triangle& triangle : scene.triangles) {
        for (const vec3& v : triangle.vertices) {
            box.lower = glm::min(box.lower, v);
            box.upper = glm::max(box.upper, v);
        }
    }
    expectBvhMatchesBruteForce(scene, box.lower, box.upper, 100000);
}

INSTANTIATE_TEST_SUITE_P(, RealModel,
                         ::testing::Values("spot.json", "cornell-box.json",
                                           "models/odedstein-cube/cube.obj"),
                         [](const auto& info) {
                             std::string name = info.param;
                             for (char& c : name) {
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             }
                             return name;
                         });

// The shader's BVH against its own brute force (--define UMBRA_BRUTE_FORCE): camera rays
// from outside and from inside the mesh, and their shadow rays.
class GpuBvh : public ::testing::TestWithParam<bool> {};

TEST_P(GpuBvh, SameHitsAsBruteForce) {
    const bool inside = GetParam();
    Scene scene = sceneWithMaterial();
    addBumpySphere(scene, 6000, vec3(0.0f), 1.0f, 0);
    for (int i = 0; i < 8; ++i)
        scene.spheres.push_back({vec3(float(i) - 3.5f, 1.3f, 0.5f), 0.3f, 0});
    scene.planes.push_back({vec3(0, -1.2f, 0), vec3(0, 1, 0), 0});
    scene.lights.push_back(test::pointLight({3, 4, 5}));
    scene.lights.push_back(test::directionalLight({-0.3f, -1.0f, 0.2f}));
    scene.camera.position = inside ? vec3(0.1f, 0.2f, 0.1f) : vec3(0.5f, 1.0f, 4.0f);
    scene.camera.target = inside ? vec3(1.0f, 0.3f, 0.5f) : vec3(0.0f);
    scene.camera.fov = inside ? 120.0f : 45.0f;
    scene.camera.width = 320;
    scene.camera.height = 320;  // 102400 rays
    const PackedScene packed = pack(scene);

    GpuOptions bruteOptions;
    bruteOptions.validation = true;
    bruteOptions.defines = {ShaderDefine::parse("UMBRA_BRUTE_FORCE")};
    VulkanRenderer brute(bruteOptions);
    VulkanRenderer& bvh = test::sharedRenderer();
    const auto renderBoth = [&](Aov aov) {
        RenderSettings settings;
        settings.aov = aov;
        return std::pair{bvh.render(packed, settings), brute.render(packed, settings)};
    };
    const auto [bvhIds, bruteIds] = renderBoth(Aov::Primitive);
    const auto [bvhDepth, bruteDepth] = renderBoth(Aov::Depth);
    const auto [bvhShadow, bruteShadow] = renderBoth(Aov::Shadow);
    std::size_t ties = 0;
    for (std::size_t i = 0; i < bvhIds.pixels.size(); ++i) {
        ASSERT_EQ(bvhDepth.pixels[i].x, bruteDepth.pixels[i].x) << "pixel " << i;
        if (bvhIds.pixels[i].x != bruteIds.pixels[i].x) {
            ++ties;
            continue;
        }
        ASSERT_EQ(bvhShadow.pixels[i].x, bruteShadow.pixels[i].x) << "pixel " << i;
    }
    EXPECT_LE(ties, bvhIds.pixels.size() / 1000);
}

INSTANTIATE_TEST_SUITE_P(, GpuBvh, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Inside" : "Outside"; });

}  // namespace
}  // namespace umbra
