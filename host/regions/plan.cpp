#include "regions/plan.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "reference/bvh.h"
#include "reference/camera.h"
#include "reference/raytrace.h"

namespace umbra {

namespace {

// The cost of [0, u) x [0, v) in cell units: the summed-area table interpolated bilinearly,
// which is exact for a cost spread evenly over each cell.
class CostIntegral {
public:
    explicit CostIntegral(const CostMap& costs)
        : columns_(costs.columns),
          rows_(costs.rows),
          sums_(static_cast<std::size_t>(columns_ + 1) * (rows_ + 1), 0.0) {
        for (int j = 0; j < rows_; ++j) {
            for (int i = 0; i < columns_; ++i) {
                sum(i + 1, j + 1) = costs.cost[static_cast<std::size_t>(j) * columns_ + i] +
                                    sum(i, j + 1) + sum(i + 1, j) - sum(i, j);
            }
        }
    }

    double below(double u, double v) const {
        const int i = std::min(static_cast<int>(u), columns_ - 1);
        const int j = std::min(static_cast<int>(v), rows_ - 1);
        const double fu = u - i;
        const double fv = v - j;
        const double top = sum(i, j) + fu * (sum(i + 1, j) - sum(i, j));
        const double bottom = sum(i, j + 1) + fu * (sum(i + 1, j + 1) - sum(i, j + 1));
        return top + fv * (bottom - top);
    }

private:
    double& sum(int i, int j) { return sums_[static_cast<std::size_t>(j) * (columns_ + 1) + i]; }
    double sum(int i, int j) const {
        return sums_[static_cast<std::size_t>(j) * (columns_ + 1) + i];
    }

    int columns_;
    int rows_;
    std::vector<double> sums_;
};

struct Planner {
    const CostMap& costs;
    int width;
    int height;
    CostIntegral integral;
    std::vector<Region> regions;

    double cost(const Region& r) const {
        const double su = double(costs.columns) / width;
        const double sv = double(costs.rows) / height;
        const double u0 = r.x * su, u1 = (r.x + r.width) * su;
        const double v0 = r.y * sv, v1 = (r.y + r.height) * sv;
        return integral.below(u1, v1) - integral.below(u0, v1) - integral.below(u1, v0) +
               integral.below(u0, v0);
    }

    // Cuts `region` across its longer side (the other where that side is one pixel) where its
    // cost divides as floor(tasks / 2) to the rest, then gives each side the tasks its cost
    // asks, at least one and at most one per pixel.
    void split(const Region& region, int tasks) {
        if (tasks == 1) {
            regions.push_back(region);
            return;
        }
        const bool acrossColumns =
            region.height == 1 || (region.width >= region.height && region.width > 1);
        const int side = acrossColumns ? region.width : region.height;
        const double total = cost(region);
        const double wanted = total * (tasks / 2) / tasks;
        auto halves = [&](int cut) {
            Region first = region;
            Region second = region;
            if (acrossColumns) {
                first.width = cut;
                second.x += cut;
                second.width -= cut;
            } else {
                first.height = cut;
                second.y += cut;
                second.height -= cut;
            }
            return std::pair(first, second);
        };
        int best = 1;
        double bestError = INFINITY;
        for (int cut = 1; cut < side; ++cut) {
            const double error = std::abs(cost(halves(cut).first) - wanted);
            if (error < bestError) {
                bestError = error;
                best = cut;
            }
        }
        const auto [first, second] = halves(best);
        const long long firstPixels = static_cast<long long>(first.width) * first.height;
        const long long secondPixels = static_cast<long long>(second.width) * second.height;
        const long long share = std::llround(tasks * cost(first) / total);
        const long long firstTasks =
            std::clamp<long long>(share, std::max<long long>(1, tasks - secondPixels),
                                  std::min<long long>(tasks - 1, firstPixels));
        split(first, static_cast<int>(firstTasks));
        split(second, tasks - static_cast<int>(firstTasks));
    }
};

}  // namespace

CostMap estimateCost(const PackedScene& scene, int cells) {
    CostMap costs;
    costs.columns = std::min(scene.width(), cells);
    costs.rows = std::min(scene.height(), cells);
    costs.cost.reserve(static_cast<std::size_t>(costs.columns) * costs.rows);
    for (int j = 0; j < costs.rows; ++j) {
        for (int i = 0; i < costs.columns; ++i) {
            const float x = static_cast<float>((i + 0.5) * scene.width() / costs.columns);
            const float y = static_cast<float>((j + 0.5) * scene.height() / costs.rows);
            reference::raysCast = 0;
            reference::traceSample(scene, reference::cameraRay(scene.uniforms, x, y),
                                   gpu::kAovNone);
            costs.cost.push_back(std::max<double>(1.0, reference::raysCast));
        }
    }
    return costs;
}

std::vector<double> regionCosts(const CostMap& costs, int width, int height,
                                const std::vector<Region>& regions) {
    const Planner planner{costs, width, height, CostIntegral(costs), {}};
    std::vector<double> result;
    for (const Region& region : regions) result.push_back(planner.cost(region));
    return result;
}

double regionCost(const CostMap& costs, int width, int height, const Region& region) {
    return regionCosts(costs, width, height, {region}).front();
}

std::vector<Region> planRegions(const CostMap& costs, int width, int height, int tasks) {
    if (tasks < 1 || static_cast<long long>(tasks) > static_cast<long long>(width) * height)
        throw std::invalid_argument("planRegions: needs 1 <= tasks <= width * height");
    Planner planner{costs, width, height, CostIntegral(costs), {}};
    planner.split({0, 0, width, height}, tasks);
    std::sort(planner.regions.begin(), planner.regions.end(),
              [](const Region& a, const Region& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
    return planner.regions;
}

}  // namespace umbra
