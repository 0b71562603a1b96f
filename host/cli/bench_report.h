#pragma once
// What `umbra bench` measured (cli.md) and its two printed forms: the table and --json.
#include <cstdint>
#include <string>
#include <vector>

#include "backend/backend.h"
#include "scene/scene.h"

namespace umbra::cli {

// The median, fastest and slowest of some values.
struct Spread {
    double median = 0.0;
    double min = 0.0;
    double max = 0.0;
};

// The figures of one variant (or of the CPU backend) over its counted frames.
struct BenchResult {
    std::string name;
    std::string flags;  // what the variant's flags say; empty on the CPU backend
    std::vector<std::string> defines;
    std::string workgroup;
    std::string shaderDir;
    std::vector<RenderStats> frames;

    Spread total() const;
    Spread upload() const;
    Spread shader() const;
    Spread readback() const;
    std::uint64_t rays() const;  // the median of the frames' counts
};

struct BenchReport {
    std::string scene;
    std::string backend;  // Backend::name()
    std::string device;
    std::string driver;
    const Scene* sceneData = nullptr;
    const PackedScene* packed = nullptr;
    int frames = 0;
    int warmup = 0;
    unsigned threads = 0;              // the CPU reference's
    std::vector<BenchResult> results;  // the baseline first
};

void printBenchTable(const BenchReport& report);
void printBenchJson(const BenchReport& report);

}  // namespace umbra::cli
