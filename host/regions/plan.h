#pragma once
// Splitting one render into regions of about equal cost, one per task of a job array
// (`umbra plan`, README "More than one machine").
#include <vector>

#include "image/image.h"
#include "pack/pack.h"

namespace umbra {

// The expected cost of the image over a grid of cells, row by row from the top: per cell, the
// rays (camera, shadow and secondary) that one sample at the cell's centre traces in the CPU
// reference. What a pixel costs follows from the rays it traces: a sky pixel one, a lit hit one
// per light more, a mirror or glass its ray tree.
struct CostMap {
    int columns = 0;
    int rows = 0;
    std::vector<double> cost;  // columns * rows
};

// The cost map of `scene` over at most `cells` x `cells` cells (fewer where the image has
// fewer pixels). Deterministic, so every task that plans gets the same regions.
CostMap estimateCost(const PackedScene& scene, int cells = 128);

// `tasks` regions that tile the width x height image, of about equal cost by `costs`: the image
// is cut in two across its longer side where the cost divides as the tasks do, and each side
// again, until each region is one task's. Needs 1 <= tasks <= width * height; regions come in
// row-major order of their first pixel.
std::vector<Region> planRegions(const CostMap& costs, int width, int height, int tasks);

// What `costs` expects of each of `regions` (the cells' costs, each cell spread evenly over
// its pixels), from one summed-area table.
std::vector<double> regionCosts(const CostMap& costs, int width, int height,
                                const std::vector<Region>& regions);

// The same for one region.
double regionCost(const CostMap& costs, int width, int height, const Region& region);

}  // namespace umbra
