#include "cli/bench_report.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

namespace umbra::cli {

namespace {

Spread spreadOf(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    // The mean of the two middle values for an even count.
    const double median = n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
    return {median, values.front(), values.back()};
}

Spread spreadOf(const std::vector<RenderStats>& frames, Timing RenderStats::*step) {
    std::vector<double> values;
    for (const RenderStats& frame : frames) values.push_back((frame.*step).seconds);
    return spreadOf(values);
}

// The clock that measured `step` in this result's frames.
Clock clockOf(const BenchResult& result, Timing RenderStats::*step) {
    return result.frames.empty() ? Clock::None : (result.frames.front().*step).clock;
}

// The time that rays/s and the ratios are taken over: what a shader experiment changes
// (the shader's own time) on the GPU, the whole frame on the CPU.
double keyTime(const BenchResult& result, bool gpu) {
    return gpu ? result.shader().median : result.total().median;
}

double mraysPerSecond(const BenchResult& result, bool gpu) {
    const double seconds = keyTime(result, gpu);
    return seconds > 0.0 ? double(result.rays()) / seconds / 1e6 : 0.0;
}

double ms(double seconds) {
    return seconds * 1e3;
}

nlohmann::json msJson(const Spread& spread) {
    return {{"median", ms(spread.median)}, {"min", ms(spread.min)}, {"max", ms(spread.max)}};
}

// "device" or "host": which clock a JSON time comes from.
std::string clockKey(Clock clock) {
    return clock == Clock::Device ? "device" : clock == Clock::Host ? "host" : "none";
}

std::string count(std::size_t n, const std::string& thing) {
    return std::to_string(n) + " " + thing + (n == 1 ? "" : "s");
}

}  // namespace

Spread BenchResult::total() const {
    return spreadOf(frames, &RenderStats::total);
}
Spread BenchResult::upload() const {
    return spreadOf(frames, &RenderStats::upload);
}
Spread BenchResult::shader() const {
    return spreadOf(frames, &RenderStats::shader);
}
Spread BenchResult::readback() const {
    return spreadOf(frames, &RenderStats::readback);
}

std::uint64_t BenchResult::rays() const {
    std::vector<double> values;
    for (const RenderStats& frame : frames) values.push_back(double(frame.rays));
    return std::uint64_t(spreadOf(values).median);
}

void printBenchJson(const BenchReport& report) {
    const bool gpu = report.backend == "gpu";
    const Scene& scene = *report.sceneData;
    const BvhStats& bvh = report.packed->bvhStats;
    nlohmann::json variants = nlohmann::json::array();
    const double baseline = keyTime(report.results.front(), gpu);
    for (const BenchResult& result : report.results) {
        nlohmann::json entry = {{"name", result.name},
                                {"frameMs", msJson(result.total())},
                                {"rays", result.rays()},
                                {"mraysPerSecond", mraysPerSecond(result, gpu)},
                                {"ratio", baseline > 0.0 ? keyTime(result, gpu) / baseline : 0.0}};
        nlohmann::json clocks = {{"frame", clockKey(clockOf(result, &RenderStats::total))}};
        if (gpu) {
            entry["defines"] = result.defines;
            entry["workgroup"] = result.workgroup;
            entry["shaderDir"] = result.shaderDir;
            entry["uploadMs"] = msJson(result.upload());
            entry["shaderMs"] = msJson(result.shader());
            entry["readbackMs"] = msJson(result.readback());
            clocks["upload"] = clockKey(clockOf(result, &RenderStats::upload));
            clocks["shader"] = clockKey(clockOf(result, &RenderStats::shader));
            clocks["readback"] = clockKey(clockOf(result, &RenderStats::readback));
        }
        entry["clocks"] = clocks;
        variants.push_back(entry);
    }
    nlohmann::json out = {
        {"scene", report.scene},
        {"backend", report.backend},
        {"device", report.device},
        {"driver", report.driver},
        {"width", scene.camera.width},
        {"height", scene.camera.height},
        {"samples", scene.samples},
        {"frames", report.frames},
        {"warmup", report.warmup},
        {"primitives",
         {{"spheres", scene.spheres.size()},
          {"planes", scene.planes.size()},
          {"triangles", scene.triangles.size()},
          {"lights", scene.lights.size()}}},
        {"bvh",
         {{"buildMs", ms(bvh.buildSeconds)},
          {"nodes", bvh.nodes},
          {"depth", bvh.depth},
          {"sahCost", bvh.sahCost}}},
        {"variants", variants},
    };
    if (!gpu) out["threads"] = report.threads;
    std::cout << out.dump(2) << '\n';
}

void printBenchTable(const BenchReport& report) {
    const bool gpu = report.backend == "gpu";
    const Scene& scene = *report.sceneData;
    const BvhStats& bvh = report.packed->bvhStats;
    std::printf("scene: %s, %dx%d, %s, %s, %s, %s, %s\n", report.scene.c_str(), scene.camera.width,
                scene.camera.height, count(scene.samples, "sample").c_str(),
                count(scene.spheres.size(), "sphere").c_str(),
                count(scene.planes.size(), "plane").c_str(),
                count(scene.triangles.size(), "triangle").c_str(),
                count(scene.lights.size(), "light").c_str());
    std::printf("bvh: %d nodes, depth %d, SAH cost %.4g, built in %.1f ms\n", bvh.nodes, bvh.depth,
                bvh.sahCost, ms(bvh.buildSeconds));
    if (gpu) {
        std::printf("device: %s, driver %s\n", report.device.c_str(), report.driver.c_str());
    } else {
        std::printf("device: %s\n", report.device.c_str());
    }
    std::printf("frames: %d per variant after %d warm-up%s; medians in ms\n", report.frames,
                report.warmup, report.results.size() > 1 ? ", interleaved frame by frame" : "");
    const BenchResult& first = report.results.front();
    const double baseline = keyTime(first, gpu);
    if (gpu) {
        std::printf("%-12s %10s %9s %10s %10s %12s %9s %7s  %s\n", "variant", "frame", "upload",
                    "shader", "read-back", "rays/frame", "Mrays/s", "ratio", "flags");
    } else {
        std::printf("%-12s %10s %12s %9s\n", "variant", "frame", "rays/frame", "Mrays/s");
    }
    for (const BenchResult& result : report.results) {
        const double ratio = baseline > 0.0 ? keyTime(result, gpu) / baseline : 0.0;
        if (gpu) {
            std::printf("%-12s %10.2f %9.2f %10.2f %10.2f %12llu %9.2f %7.3f  %s\n",
                        result.name.c_str(), ms(result.total().median), ms(result.upload().median),
                        ms(result.shader().median), ms(result.readback().median),
                        static_cast<unsigned long long>(result.rays()), mraysPerSecond(result, gpu),
                        ratio, result.flags.c_str());
        } else {
            std::printf("%-12s %10.2f %12llu %9.2f\n", result.name.c_str(),
                        ms(result.total().median), static_cast<unsigned long long>(result.rays()),
                        mraysPerSecond(result, gpu));
        }
    }
    if (gpu) {
        std::printf("clocks: frame %s, upload %s, read-back %s, shader %s\n",
                    clockName(clockOf(first, &RenderStats::total)).c_str(),
                    clockName(clockOf(first, &RenderStats::upload)).c_str(),
                    clockName(clockOf(first, &RenderStats::readback)).c_str(),
                    clockName(clockOf(first, &RenderStats::shader)).c_str());
        std::printf(
            "Mrays/s: rays over the shader time; ratio: shader time over the "
            "baseline's\n");
    } else {
        std::printf("clocks: frame %s\n", clockName(clockOf(first, &RenderStats::total)).c_str());
    }
}

}  // namespace umbra::cli
