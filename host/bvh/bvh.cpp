#include "bvh/bvh.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <future>
#include <limits>
#include <thread>

#include <glm/common.hpp>

#include "base/errors.h"

namespace umbra {

namespace {

using glm::vec3;

constexpr int kBins = 32;
constexpr int kSmallestSplit = 2;       // fewer primitives always make a leaf
constexpr float kTraversalCost = 1.0f;  // relative to one primitive test
// Past this depth the builder splits at the object median, so that no tree is deeper than
// about log2(n / kBvhMaxLeafSize) more levels (40 + 21 for 16M primitives), which keeps the
// 4-wide tree's stack need (BvhStats::stackNeed) within kBvhStackSize in practice.
constexpr int kSahDepthLimit = 40;
// Subtrees this large are built on a thread of their own.
constexpr std::size_t kParallelThreshold = 64 * 1024;

Box emptyBox() {
    const float inf = std::numeric_limits<float>::infinity();
    return {vec3(inf), vec3(-inf)};
}

// The binning loops call these millions of times, and GCC at -O2 left them as calls (a
// quarter of the build time of 1M triangles): hence per component and always inlined.
[[gnu::always_inline]] inline void grow(Box& box, const Box& other) {
    for (int axis = 0; axis < 3; ++axis) {
        box.lower[axis] = std::min(box.lower[axis], other.lower[axis]);
        box.upper[axis] = std::max(box.upper[axis], other.upper[axis]);
    }
}

[[gnu::always_inline]] inline void grow(Box& box, vec3 point) {
    grow(box, Box{point, point});
}

[[gnu::always_inline]] inline float halfArea(const Box& box) {
    const vec3 d = glm::max(box.upper - box.lower, vec3(0.0f));
    return d.x * d.y + d.y * d.z + d.z * d.x;
}

// Halves first: lower + upper may overflow for coordinates near the float limit.
vec3 centroid(const Box& box) {
    return 0.5f * box.lower + 0.5f * box.upper;
}

// The binary tree as the builder makes it, flattened depth-first: an inner node's first
// child is the next node. count = primitives of a leaf (0 for an inner node); link = a
// leaf's first entry in the leaf order, or an inner node's second child.
struct BinaryNode {
    Box box;
    int count;
    int link;
};

BinaryNode makeNode(const Box& box, int count, int link) {
    return {box, count, link};
}

// A set of primitives' bounds and the bounds of their centroids.
struct Extent {
    Box bounds;
    Box centroids;
};

struct Split {
    int axis = -1;
    int bin = 0;  // primitives in bins 0..bin go first
    float cost = std::numeric_limits<float>::infinity();
};

// A primitive as the builder sees it: its box, its centroid and its index in the boxes
// given to buildBvh. The builder partitions these records themselves rather than indices
// into the boxes, so that every pass over a node reads memory in order.
struct Reference {
    Box box;
    vec3 centroid;
    std::uint32_t index;
};

class Builder {
public:
    Builder(std::span<const Box> boxes, unsigned threads)
        : spareThreads_(threads > 0 ? threads - 1 : 0) {
        references_.reserve(boxes.size());
        for (std::size_t i = 0; i < boxes.size(); ++i) {
            references_.push_back({boxes[i], centroid(boxes[i]), static_cast<std::uint32_t>(i)});
        }
    }

    // The leaf order: indices into the boxes, leaf after leaf.
    std::vector<std::uint32_t> order() const {
        std::vector<std::uint32_t> order;
        order.reserve(references_.size());
        for (const Reference& reference : references_) order.push_back(reference.index);
        return order;
    }

    // Appends the subtree over references_[begin, end) to `nodes` depth-first; its inner nodes'
    // second-child indices are relative to `base`, the index `nodes[0]` will have in the
    // final list.
    void build(std::size_t begin, std::size_t end, int depth, const Extent& extent,
               std::vector<BinaryNode>& nodes, int base) {
        const Box& bounds = extent.bounds;
        const Box& centroidBounds = extent.centroids;
        const std::size_t count = end - begin;
        const auto leaf = [&] {
            nodes.push_back(makeNode(bounds, static_cast<int>(count), static_cast<int>(begin)));
        };
        if (count < kSmallestSplit) return leaf();

        std::size_t middle = begin;
        const Split split = depth < kSahDepthLimit ? bestSplit(begin, end, extent) : Split{};
        if (split.axis >= 0 &&
            (split.cost < static_cast<float>(count) || count > gpu::kBvhMaxLeafSize)) {
            const BinMapping mapping(centroidBounds, count);
            middle = static_cast<std::size_t>(
                std::partition(references_.begin() + begin, references_.begin() + end,
                               [&](const Reference& reference) {
                                   return mapping.bin(reference.centroid, split.axis) <= split.bin;
                               }) -
                references_.begin());
        } else if (count <= gpu::kBvhMaxLeafSize) {
            return leaf();
        }
        if (middle == begin || middle == end) {
            // No useful SAH split (coincident centroids, or too deep): the object median
            // along the widest centroid axis keeps the depth logarithmic.
            const vec3 extent = centroidBounds.upper - centroidBounds.lower;
            const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                             : extent.y >= extent.z                       ? 1
                                                                          : 2;
            middle = begin + count / 2;
            std::nth_element(references_.begin() + begin, references_.begin() + middle,
                             references_.begin() + end,
                             [&](const Reference& a, const Reference& b) {
                                 return a.centroid[axis] < b.centroid[axis];
                             });
        }
        const Extent first = extentOf(begin, middle);
        const Extent second = extentOf(middle, end);

        const std::size_t self = nodes.size();
        nodes.push_back({});
        if (count >= kParallelThreshold && takeThread()) {
            // The second subtree goes to a thread of its own, into a list of its own that
            // is appended once both are done.
            std::vector<BinaryNode> secondNodes;
            auto future = std::async(
                std::launch::async, [&] { build(middle, end, depth + 1, second, secondNodes, 0); });
            build(begin, middle, depth + 1, first, nodes, base);
            future.get();
            const int secondIndex = base + static_cast<int>(nodes.size());
            nodes[self] = makeNode(bounds, 0, secondIndex);
            for (BinaryNode node : secondNodes) {
                if (node.count == 0) node.link += secondIndex;
                nodes.push_back(node);
            }
        } else {
            build(begin, middle, depth + 1, first, nodes, base);
            const int secondIndex = base + static_cast<int>(nodes.size());
            nodes[self] = makeNode(bounds, 0, secondIndex);
            build(middle, end, depth + 1, second, nodes, base);
        }
    }

    Extent extentOf(std::size_t begin, std::size_t end) const {
        Extent extent = {emptyBox(), emptyBox()};
        for (std::size_t i = begin; i < end; ++i) {
            grow(extent.bounds, references_[i].box);
            grow(extent.centroids, references_[i].centroid);
        }
        return extent;
    }

private:
    // Which of the kBins bins along an axis a centroid falls in; binning and partitioning
    // use this one function, so the bins' bounds are exactly the children's.
    // Small nodes get fewer bins: no more than they have primitives.
    struct BinMapping {
        BinMapping(const Box& centroidBounds, std::size_t primitives)
            : lower(centroidBounds.lower),
              bins(static_cast<int>(std::min<std::size_t>(kBins, primitives))) {
            const vec3 extent = centroidBounds.upper - centroidBounds.lower;
            for (int axis = 0; axis < 3; ++axis) {
                scale[axis] = extent[axis] > 0.0f ? float(bins) / extent[axis] : 0.0f;
            }
        }
        // Written so that NaN or infinity (extents beyond float range) land in a valid bin.
        int bin(vec3 centroid, int axis) const {
            const float position = (centroid[axis] - lower[axis]) * scale[axis];
            if (!(position > 0.0f)) return 0;
            return position < float(bins) ? static_cast<int>(position) : bins - 1;
        }
        vec3 lower;
        int bins;
        vec3 scale;
    };

    bool takeThread() {
        unsigned spare = spareThreads_.load();
        while (spare > 0) {
            if (spareThreads_.compare_exchange_weak(spare, spare - 1)) return true;
        }
        return false;
    }

    // The binned surface area heuristic, on every axis in one pass over the primitives. A
    // parent of zero area (all on a line) gives NaN costs, so no split: the median.
    Split bestSplit(std::size_t begin, std::size_t end, const Extent& extent) const {
        const float parentArea = halfArea(extent.bounds);
        const BinMapping mapping(extent.centroids, end - begin);
        const int binCount = mapping.bins;
        std::array<std::array<Box, kBins>, 3> bins;
        std::array<std::array<int, kBins>, 3> counts;
        for (int axis = 0; axis < 3; ++axis) {
            for (int bin = 0; bin < binCount; ++bin) {
                bins[axis][bin] = emptyBox();
                counts[axis][bin] = 0;
            }
        }
        for (std::size_t i = begin; i < end; ++i) {
            const Reference& reference = references_[i];
            for (int axis = 0; axis < 3; ++axis) {
                const int bin = mapping.bin(reference.centroid, axis);
                grow(bins[axis][bin], reference.box);
                ++counts[axis][bin];
            }
        }
        Split best;
        for (int axis = 0; axis < 3; ++axis) {
            if (!(mapping.scale[axis] > 0.0f)) continue;
            // Sweep from the right, then from the left, costing each of the kBins - 1 planes.
            std::array<float, kBins> rightArea;
            std::array<int, kBins> rightCount;
            Box sweep = emptyBox();
            int sum = 0;
            for (int bin = binCount - 1; bin > 0; --bin) {
                grow(sweep, bins[axis][bin]);
                sum += counts[axis][bin];
                rightArea[bin] = halfArea(sweep);
                rightCount[bin] = sum;
            }
            sweep = emptyBox();
            sum = 0;
            for (int bin = 0; bin < binCount - 1; ++bin) {
                grow(sweep, bins[axis][bin]);
                sum += counts[axis][bin];
                if (sum == 0 || rightCount[bin + 1] == 0) continue;
                const float cost =
                    kTraversalCost + (halfArea(sweep) * float(sum) +
                                      rightArea[bin + 1] * float(rightCount[bin + 1])) /
                                         parentArea;
                if (cost < best.cost) best = {axis, bin, cost};
            }
        }
        return best;
    }

    std::vector<Reference> references_;
    std::atomic<unsigned> spareThreads_;
};

// A leaf's traversal reference (shaders/layout.h): its first entry and count in one int.
int leafReference(int first, int count) {
    return ~((first << gpu::kBvhLeafCountBits) | count);
}

// The binary nodes that become the children of one 4-wide node: inner binary node `index`'s
// two children, then, while there is room, the inner one of largest area replaced by its own
// two, so that the boxes a ray most likely enters are tested together. In place, so that
// the children stay in leaf order.
struct WideChildren {
    std::array<int, gpu::kBvhWidth> nodes;
    int count;
};

WideChildren wideChildren(const std::vector<BinaryNode>& tree, int index) {
    WideChildren children = {{index + 1, tree[index].link}, 2};
    while (children.count < gpu::kBvhWidth) {
        int widest = -1;
        for (int c = 0; c < children.count; ++c) {
            const BinaryNode& child = tree[children.nodes[c]];
            if (child.count == 0 &&
                (widest < 0 || halfArea(child.box) > halfArea(tree[children.nodes[widest]].box))) {
                widest = c;
            }
        }
        if (widest < 0) break;
        const int opened = children.nodes[widest];
        for (int c = children.count; c > widest + 1; --c) children.nodes[c] = children.nodes[c - 1];
        children.nodes[widest] = opened + 1;
        children.nodes[widest + 1] = tree[opened].link;
        ++children.count;
    }
    return children;
}

// A node of no children yet: every slot kBvhEmptyChild behind a box no ray enters.
gpu::BvhNode emptyWideNode() {
    gpu::BvhNode node;
    for (gpu::ChildFloats* bound :
         {&node.lowerX, &node.upperX, &node.lowerY, &node.upperY, &node.lowerZ, &node.upperZ}) {
        bound->fill(std::numeric_limits<float>::infinity());
    }
    node.children = glm::ivec4(gpu::kBvhEmptyChild);
    return node;
}

void setChildBox(gpu::BvhNode& node, int c, const Box& box) {
    node.lowerX[c] = box.lower.x;
    node.upperX[c] = box.upper.x;
    node.lowerY[c] = box.lower.y;
    node.upperY[c] = box.upper.y;
    node.lowerZ[c] = box.lower.z;
    node.upperZ[c] = box.upper.z;
}

// Appends the 4-wide subtree of inner binary node `index` to `nodes` depth-first; returns
// its root's index.
int collapse(const std::vector<BinaryNode>& tree, int index, std::vector<gpu::BvhNode>& nodes) {
    const int self = static_cast<int>(nodes.size());
    nodes.emplace_back();
    const WideChildren children = wideChildren(tree, index);
    gpu::BvhNode node = emptyWideNode();
    for (int c = 0; c < children.count; ++c) {
        const BinaryNode& child = tree[children.nodes[c]];
        setChildBox(node, c, child.box);
        node.children[c] = child.count == 0 ? collapse(tree, children.nodes[c], nodes)
                                            : leafReference(child.link, child.count);
    }
    nodes[self] = node;
    return self;
}

// The layout both traversals read (shaders/layout.h BvhNode). A tree that is one leaf gets a
// root with that leaf as its only child.
std::vector<gpu::BvhNode> collapsed(const std::vector<BinaryNode>& tree) {
    std::vector<gpu::BvhNode> nodes;
    if (tree[0].count > 0) {
        nodes.push_back(emptyWideNode());
        setChildBox(nodes[0], 0, tree[0].box);
        nodes[0].children[0] = leafReference(tree[0].link, tree[0].count);
        return nodes;
    }
    nodes.reserve(tree.size() / 2);
    collapse(tree, 0, nodes);
    return nodes;
}

// The 4-wide tree's figures. The root's box is the binary root's: the union of its children.
void measure(const std::vector<gpu::BvhNode>& nodes, const Box& rootBox, BvhStats& stats) {
    const float rootArea = halfArea(rootBox);
    const auto share = [&](const Box& box) {
        return rootArea > 0.0f ? double(halfArea(box)) / rootArea : 1.0;
    };
    // Depth-first walk with an explicit stack: a node, its depth and box, and the stack
    // entries the traversals may hold when they reach it.
    struct Visit {
        int node;
        int depth;
        Box box;
        int stack;
    };
    std::vector<Visit> visits = {{0, 0, rootBox, 1}};
    double cost = 0.0;
    while (!visits.empty()) {
        const Visit visit = visits.back();
        visits.pop_back();
        const gpu::BvhNode& node = nodes[visit.node];
        int children = 0;
        for (int c = 0; c < gpu::kBvhWidth; ++c) {
            children += node.children[c] != gpu::kBvhEmptyChild;
        }
        // Popped, it leaves its place to its children, all of which may be pushed.
        const int stack = visit.stack - 1 + children;
        stats.stackNeed = std::max(stats.stackNeed, stack);
        cost += share(visit.box) * kTraversalCost * children;  // each child's box is tested
        for (int c = 0; c < children; ++c) {
            const int child = node.children[c];
            const Box box = {{node.lowerX[c], node.lowerY[c], node.lowerZ[c]},
                             {node.upperX[c], node.upperY[c], node.upperZ[c]}};
            stats.depth = std::max(stats.depth, visit.depth + 1);
            if (child >= 0) {
                visits.push_back({child, visit.depth + 1, box, stack});
            } else {
                const int count = ~child & gpu::kBvhLeafCountMask;
                ++stats.leaves;
                stats.largestLeaf = std::max(stats.largestLeaf, count);
                cost += share(box) * count;
            }
        }
    }
    stats.sahCost = cost;
}

}  // namespace

Bvh buildBvh(std::span<const Box> boxes, unsigned threads) {
    const auto start = std::chrono::steady_clock::now();
    Bvh bvh;
    if (boxes.empty()) return bvh;
    // The traversals' stacks keep a leaf's first entry above the bits of its count.
    if (boxes.size() > static_cast<std::size_t>(gpu::kBvhMaxPrimitives)) {
        throw InputError("too many primitives for one BVH (at most 2^27)");
    }
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    Builder builder(boxes, threads == 0 ? cores : threads);
    std::vector<BinaryNode> tree;
    tree.reserve(2 * boxes.size());
    builder.build(0, boxes.size(), 0, builder.extentOf(0, boxes.size()), tree, 0);
    bvh.order = builder.order();
    bvh.nodes = collapsed(tree);
    measure(bvh.nodes, tree[0].box, bvh.stats);
    bvh.stats.nodes = static_cast<int>(bvh.nodes.size());
    if (bvh.stats.stackNeed > gpu::kBvhStackSize) {
        throw InputError("the BVH may need " + std::to_string(bvh.stats.stackNeed) +
                         " traversal stack entries, more than the stack (" +
                         std::to_string(gpu::kBvhStackSize) + ") holds");
    }
    bvh.stats.buildSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return bvh;
}

}  // namespace umbra
