#pragma once
// A binned-SAH bounding volume hierarchy over boxes, built binary and collapsed into the
// 4-wide gpu::BvhNode layout of shaders/layout.h, flattened depth-first, where each node
// holds its children's boxes (DESIGN.md: built once per scene, part of the PackedScene,
// traversed by both backends).
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "shaders/layout.h"

namespace umbra {

struct Box {
    glm::vec3 lower;
    glm::vec3 upper;
};

struct BvhStats {
    int nodes = 0;  // gpu::BvhNode entries: the inner nodes of the 4-wide tree
    int leaves = 0;
    int depth = 0;         // levels of the 4-wide tree below the root, leaves included
    int largestLeaf = 0;   // primitives
    int stackNeed = 0;     // the most traversal stack entries a ray may need
    double sahCost = 0.0;  // expected cost of a random ray: 1 per box test, 1 per primitive
    double buildSeconds = 0.0;
};

struct Bvh {
    std::vector<gpu::BvhNode> nodes;
    std::vector<std::uint32_t> order;  // leaf order: indices into the boxes given to buildBvh
    BvhStats stats;
};

// Builds the tree over `boxes` (each primitive's bounds), using up to `threads` threads
// (0: every core). The result's stack need is at most gpu::kBvhStackSize (the builder falls
// back to median splits to keep the tree shallow); it throws InputError if it is not.
Bvh buildBvh(std::span<const Box> boxes, unsigned threads = 0);

}  // namespace umbra
