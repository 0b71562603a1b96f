// umbra_embree_bench (README "Embree comparison"): the rays that `umbra bench` counts, cast
// through Embree 3 instead, on the same packed scene and the same cores, so that umbra's
// Mrays/s has a yardstick. Built in the `bench` preset only, and only where Embree is
// installed: umbra itself never links it.
//
// Per frame, as raytrace.comp and the CPU reference cast them: one camera ray per sample
// (shading.md §1), and at its hit one shadow ray per light in front of the shading normal
// (§3 dStr > 0, §4), blocked or not. Nothing is shaded: Embree's figure is traversal only,
// umbra's frames also shade.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iostream>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <embree3/rtcore.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "pack/pack.h"
#include "reference/camera.h"
#include "reference/intersect.h"

namespace {

using namespace umbra;
using reference::Hit;
using reference::Ray;
using reference::Surface;
using reference::vec2;
using reference::vec3;

constexpr const char* kProgram = "umbra_embree_bench";

// rtcNewDevice or rtcCommitScene failed: exit 3, as umbra's DeviceError.
struct EmbreeError : std::runtime_error {
    explicit EmbreeError(const std::string& message) : std::runtime_error(message) {}
};

// The geometry ids of the Embree scene; the planes are not in it (see Tracer).
constexpr unsigned kTriangleGeometry = 0;
constexpr unsigned kSphereGeometry = 1;

// Packets of this many rays in the --packets mode (rtcIntersect8, rtcOccluded8).
constexpr int kPacketSize = 8;

struct Options {
    std::string scene;
    unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    int frames = 5;
    int warmup = 1;
    bool json = false;
    bool packets = false;
    bool quiet = false;
};

// The device and the scene, released in that order's reverse. Embree reports errors to a
// callback; the first message is kept for the one-line error.
class Embree {
public:
    explicit Embree(unsigned threads) {
        const std::string config = "threads=" + std::to_string(threads);
        device_ = rtcNewDevice(config.c_str());
        if (device_ == nullptr) {
            throw EmbreeError("rtcNewDevice(\"" + config + "\") failed with error " +
                              std::to_string(int(rtcGetDeviceError(nullptr))));
        }
        rtcSetDeviceErrorFunction(device_, recordError, &firstError_);
        scene_ = rtcNewScene(device_);
        check("rtcNewScene");
    }
    ~Embree() {
        if (scene_ != nullptr) rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
    }
    Embree(const Embree&) = delete;
    Embree& operator=(const Embree&) = delete;

    RTCDevice device() const { return device_; }
    RTCScene scene() const { return scene_; }

    void check(const std::string& step) const {
        const RTCError error = rtcGetDeviceError(device_);
        if (error == RTC_ERROR_NONE) return;
        throw EmbreeError(
            step + " failed: " +
            (firstError_.empty() ? "error " + std::to_string(int(error)) : firstError_));
    }

private:
    static void recordError(void* firstError, RTCError, const char* message) {
        auto& text = *static_cast<std::string*>(firstError);
        if (text.empty()) text = message != nullptr ? message : "unknown error";
    }

    std::string firstError_;
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
};

// The packed spheres and triangles (in the packed order, so that Embree's primID is the
// index there) in a high-quality BVH; returns the seconds rtcCommitScene took.
double buildScene(Embree& embree, const PackedScene& packed) {
    const RTCScene scene = embree.scene();
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_NONE);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);

    if (!packed.triangles.empty()) {
        const std::size_t count = packed.triangles.size();
        const RTCGeometry geometry = rtcNewGeometry(embree.device(), RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
        // umbra's triangles carry their own corners, so Embree's do too (no shared vertices).
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * count));
        auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), count));
        embree.check("the triangle buffers");
        for (std::size_t i = 0; i < count; ++i) {
            const gpu::Triangle& triangle = packed.triangles[i];
            const gpu::vec4 corners[3] = {triangle.vertex0, triangle.vertex1, triangle.vertex2};
            for (std::size_t k = 0; k < 3; ++k) {
                for (std::size_t axis = 0; axis < 3; ++axis) {
                    vertices[9 * i + 3 * k + axis] = corners[k][int(axis)];
                }
                indices[3 * i + k] = unsigned(3 * i + k);
            }
        }
        rtcCommitGeometry(geometry);
        rtcAttachGeometryByID(scene, geometry, kTriangleGeometry);
        rtcReleaseGeometry(geometry);
    }

    if (!packed.spheres.empty()) {
        const std::size_t count = packed.spheres.size();
        const RTCGeometry geometry =
            rtcNewGeometry(embree.device(), RTC_GEOMETRY_TYPE_SPHERE_POINT);
        rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
        auto* centersRadii = static_cast<float*>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), count));
        embree.check("the sphere buffer");
        for (std::size_t i = 0; i < count; ++i) {
            for (std::size_t c = 0; c < 4; ++c) {
                centersRadii[4 * i + c] = packed.spheres[i].centerRadius[int(c)];
            }
        }
        rtcCommitGeometry(geometry);
        rtcAttachGeometryByID(scene, geometry, kSphereGeometry);
        rtcReleaseGeometry(geometry);
    }
    embree.check("building the geometry");

    const auto start = std::chrono::steady_clock::now();
    rtcCommitScene(scene);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    embree.check("rtcCommitScene");
    return seconds;
}

// A shadow ray of shading.md §4, and the end of its blocking interval.
struct ShadowRay {
    Ray ray;
    float tMax;
};

// The queries of umbra's bvh.h (closestHit, transmittance) answered by Embree, in umbra's
// primitive ids. The planes are unbounded, so they stay outside Embree's tree as they stay
// outside umbra's BVH: umbra's own plane test, in plain C++, first; then Embree, whose
// closest-hit query only looks nearer than the nearest plane.
class Tracer {
public:
    Tracer(const PackedScene& packed, RTCScene scene) : packed_(packed), scene_(scene) {}

    const PackedScene& packed() const { return packed_; }

    // shading.md §2 with t_min = 0 (camera rays).
    bool closestHit(const Ray& ray, Hit& hit) const {
        nearestPlane(ray, hit);
        RTCRayHit query;
        setRay(query.ray, ray, hit.t);
        query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        query.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        rtcIntersect1(scene_, &context, &query);
        takeEmbreeHit(query.hit.geomID, query.hit.primID, query.ray.tfar, query.hit.u, query.hit.v,
                      hit);
        return hit.primitive != gpu::kNoPrimitive;
    }

    // shading.md §4: any hit at t in (0, tMax).
    bool occluded(const ShadowRay& shadow) const {
        if (planeBlocks(shadow)) return true;
        RTCRay query;
        setRay(query, shadow.ray, shadow.tMax);
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        rtcOccluded1(scene_, &context, &query);
        return query.tfar == -INFINITY;  // how Embree marks a blocked ray
    }

    // The nearest plane hit with t > 0, or none (t = infinity); as bvh.cpp's closestHit.
    void nearestPlane(const Ray& ray, Hit& hit) const {
        const gpu::ivec4 counts = packed_.uniforms.counts;
        hit.t = INFINITY;
        hit.primitive = gpu::kNoPrimitive;
        float t = 0.0f;
        for (int i = 0; i < counts.y; ++i) {
            if (reference::intersectPlane(packed_.planes[i], ray, 0.0f, t) && t < hit.t) {
                hit.t = t;
                hit.primitive = counts.x + i;
            }
        }
    }

    bool planeBlocks(const ShadowRay& shadow) const {
        float t = 0.0f;
        for (const gpu::Plane& plane : packed_.planes) {
            if (reference::intersectPlane(plane, shadow.ray, 0.0f, t) && t < shadow.tMax) {
                return true;
            }
        }
        return false;
    }

    // Embree's hit, if it found one (nearer than hit.t, which it was given as tfar).
    void takeEmbreeHit(unsigned geometry, unsigned primitive, float t, float u, float v,
                       Hit& hit) const {
        const gpu::ivec4 counts = packed_.uniforms.counts;
        if (geometry == kSphereGeometry) {
            hit.t = t;
            hit.primitive = int(primitive);
        } else if (geometry == kTriangleGeometry) {
            hit.t = t;
            hit.primitive = counts.x + counts.y + int(primitive);
            hit.barycentrics = vec2(u, v);  // Embree's u, v weigh v1, v2: umbra's b1, b2
        }
    }

    RTCScene scene() const { return scene_; }

private:
    static void setRay(RTCRay& query, const Ray& ray, float tMax) {
        query.org_x = ray.origin.x;
        query.org_y = ray.origin.y;
        query.org_z = ray.origin.z;
        query.tnear = 0.0f;
        query.dir_x = ray.direction.x;
        query.dir_y = ray.direction.y;
        query.dir_z = ray.direction.z;
        query.time = 0.0f;
        query.tfar = tMax;
        query.mask = ~0u;
        query.id = 0;
        query.flags = 0;
    }

    const PackedScene& packed_;
    RTCScene scene_;
};

// shading.md §3 and §4, as shade() decides them: the shadow ray towards the light if it is
// in front of the shading normal (dStr > 0, NaN counting as behind), else none.
std::optional<ShadowRay> shadowRayTowards(const gpu::Light& light, const Surface& surface,
                                          float shadowBias) {
    vec3 L;
    float d = 0.0f;
    if (light.info.x == gpu::kLightDirectional) {
        L = -vec3(light.direction);
    } else {
        const vec3 toLight = vec3(light.position) - surface.position;
        d = reference::length(toLight);
        L = toLight / d;
    }
    const float dStr = reference::dot(L, surface.normal);
    if (!(dStr > 0.0f)) return std::nullopt;
    const float tMax = light.info.x == gpu::kLightDirectional ? INFINITY : d - shadowBias;
    return ShadowRay{{surface.position + surface.geometricNormal * shadowBias, L}, tMax};
}

float shadowBiasOf(const PackedScene& packed) {
    return packed.uniforms.ambient.w;
}

// One row of the image with single-ray queries; returns the rays cast.
std::uint64_t traceRow(const Tracer& tracer, int y) {
    const PackedScene& packed = tracer.packed();
    const int n = packed.uniforms.image.z;
    std::uint64_t rays = 0;
    for (int x = 0; x < packed.width(); ++x) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const vec2 s = reference::samplePosition(i, j, n);
                const Ray ray =
                    reference::cameraRay(packed.uniforms, float(x) + s.x, float(y) + s.y);
                rays += 1;
                Hit hit;
                if (!tracer.closestHit(ray, hit)) continue;
                const Surface surface = reference::hitSurface(packed, ray, hit);
                for (const gpu::Light& light : packed.lights) {
                    const auto shadow = shadowRayTowards(light, surface, shadowBiasOf(packed));
                    if (!shadow) continue;
                    rays += 1;
                    tracer.occluded(*shadow);
                }
            }
        }
    }
    return rays;
}

// One row with 8-wide packets: 8 neighbouring pixels' camera rays (per sample), then per
// light the shadow rays of the lanes that need one. The same rays as traceRow.
std::uint64_t traceRowInPackets(const Tracer& tracer, int y) {
    const PackedScene& packed = tracer.packed();
    const int n = packed.uniforms.image.z;
    const float shadowBias = shadowBiasOf(packed);
    std::uint64_t rays = 0;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const vec2 s = reference::samplePosition(i, j, n);
            for (int x0 = 0; x0 < packed.width(); x0 += kPacketSize) {
                alignas(32) int valid[kPacketSize];
                RTCRayHit8 query;
                Ray cameraRays[kPacketSize];
                Hit hits[kPacketSize];
                for (int lane = 0; lane < kPacketSize; ++lane) {
                    const int x = x0 + lane;
                    valid[lane] = x < packed.width() ? -1 : 0;
                    query.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
                    query.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
                    if (valid[lane] == 0) continue;
                    const Ray ray =
                        reference::cameraRay(packed.uniforms, float(x) + s.x, float(y) + s.y);
                    cameraRays[lane] = ray;
                    tracer.nearestPlane(ray, hits[lane]);
                    query.ray.org_x[lane] = ray.origin.x;
                    query.ray.org_y[lane] = ray.origin.y;
                    query.ray.org_z[lane] = ray.origin.z;
                    query.ray.tnear[lane] = 0.0f;
                    query.ray.dir_x[lane] = ray.direction.x;
                    query.ray.dir_y[lane] = ray.direction.y;
                    query.ray.dir_z[lane] = ray.direction.z;
                    query.ray.time[lane] = 0.0f;
                    query.ray.tfar[lane] = hits[lane].t;
                    query.ray.mask[lane] = ~0u;
                    query.ray.id[lane] = unsigned(lane);
                    query.ray.flags[lane] = 0;
                    rays += 1;
                }
                RTCIntersectContext context;
                rtcInitIntersectContext(&context);
                context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // neighbouring pixels
                rtcIntersect8(valid, tracer.scene(), &context, &query);

                std::optional<Surface> surfaces[kPacketSize];
                for (int lane = 0; lane < kPacketSize; ++lane) {
                    if (valid[lane] == 0) continue;
                    tracer.takeEmbreeHit(query.hit.geomID[lane], query.hit.primID[lane],
                                         query.ray.tfar[lane], query.hit.u[lane], query.hit.v[lane],
                                         hits[lane]);
                    if (hits[lane].primitive == gpu::kNoPrimitive) continue;
                    surfaces[lane] = reference::hitSurface(packed, cameraRays[lane], hits[lane]);
                }

                for (const gpu::Light& light : packed.lights) {
                    alignas(32) int shadowValid[kPacketSize];
                    RTCRay8 shadowQuery;
                    bool any = false;
                    for (int lane = 0; lane < kPacketSize; ++lane) {
                        shadowValid[lane] = 0;
                        if (!surfaces[lane]) continue;
                        const auto shadow = shadowRayTowards(light, *surfaces[lane], shadowBias);
                        if (!shadow) continue;
                        rays += 1;
                        if (tracer.planeBlocks(*shadow)) continue;  // blocked: Embree not asked
                        shadowValid[lane] = -1;
                        any = true;
                        shadowQuery.org_x[lane] = shadow->ray.origin.x;
                        shadowQuery.org_y[lane] = shadow->ray.origin.y;
                        shadowQuery.org_z[lane] = shadow->ray.origin.z;
                        shadowQuery.tnear[lane] = 0.0f;
                        shadowQuery.dir_x[lane] = shadow->ray.direction.x;
                        shadowQuery.dir_y[lane] = shadow->ray.direction.y;
                        shadowQuery.dir_z[lane] = shadow->ray.direction.z;
                        shadowQuery.time[lane] = 0.0f;
                        shadowQuery.tfar[lane] = shadow->tMax;
                        shadowQuery.mask[lane] = ~0u;
                        shadowQuery.id[lane] = unsigned(lane);
                        shadowQuery.flags[lane] = 0;
                    }
                    if (any) {
                        RTCIntersectContext shadowContext;
                        rtcInitIntersectContext(&shadowContext);
                        rtcOccluded8(shadowValid, tracer.scene(), &shadowContext, &shadowQuery);
                    }
                }
            }
        }
    }
    return rays;
}

using RowTracer = std::function<std::uint64_t(const Tracer&, int)>;

// One frame: rows handed out one at a time to `threads` threads, the caller among them, as
// the CPU reference renders (host/reference/raytrace.cpp); returns the rays cast.
std::uint64_t traceFrame(const Tracer& tracer, unsigned threads, const RowTracer& traceOneRow) {
    const int height = tracer.packed().height();
    std::atomic<int> nextRow{0};
    std::atomic<std::uint64_t> rays{0};
    auto work = [&] {
        std::uint64_t threadRays = 0;
        for (int y = nextRow++; y < height; y = nextRow++) threadRays += traceOneRow(tracer, y);
        rays += threadRays;
    };
    {
        std::vector<std::jthread> pool;  // joined at the end of this block
        const unsigned used = std::min<unsigned>(threads, unsigned(height));
        for (unsigned i = 1; i < used; ++i) pool.emplace_back(work);
        work();
    }
    return rays.load();
}

struct Spread {
    double median = 0.0;
    double min = 0.0;
    double max = 0.0;
};

// As umbra bench: the mean of the two middle values for an even count.
Spread spreadOf(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    const double median = n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
    return {median, values.front(), values.back()};
}

struct ModeResult {
    std::string name;     // "single", "packet8"
    std::string queries;  // the Embree calls it makes
    Spread frameSeconds;
    std::uint64_t rays = 0;

    double mraysPerSecond() const {
        return frameSeconds.median > 0.0 ? double(rays) / frameSeconds.median / 1e6 : 0.0;
    }
};

ModeResult timeFrames(const Tracer& tracer, const Options& options, const std::string& name,
                      const std::string& queries, const RowTracer& traceOneRow) {
    ModeResult result{name, queries, {}, 0};
    std::vector<double> seconds;
    std::vector<double> rays;
    for (int round = 0; round < options.warmup + options.frames; ++round) {
        const auto start = std::chrono::steady_clock::now();
        const std::uint64_t frameRays = traceFrame(tracer, options.threads, traceOneRow);
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (round < options.warmup) continue;
        seconds.push_back(elapsed);
        rays.push_back(double(frameRays));
    }
    result.frameSeconds = spreadOf(seconds);
    result.rays = std::uint64_t(spreadOf(rays).median);
    return result;
}

nlohmann::json msJson(const Spread& seconds) {
    return {
        {"median", seconds.median * 1e3}, {"min", seconds.min * 1e3}, {"max", seconds.max * 1e3}};
}

void printJson(const Options& options, const PackedScene& packed, double buildSeconds,
               const std::vector<ModeResult>& results) {
    const gpu::ivec4 counts = packed.uniforms.counts;
    nlohmann::json out = {
        {"scene", options.scene},
        {"embree", RTC_VERSION_STRING},
        {"buildQuality", "high"},
        {"width", packed.width()},
        {"height", packed.height()},
        {"samples", packed.uniforms.image.z * packed.uniforms.image.z},
        {"threads", options.threads},
        {"frames", options.frames},
        {"warmup", options.warmup},
        {"primitives",
         {{"spheres", counts.x},
          {"planes", counts.y},
          {"triangles", counts.z},
          {"lights", counts.w}}},
        {"planeTest", "umbra's, in C++, before each Embree query"},
        {"buildMs", buildSeconds * 1e3},
    };
    for (const ModeResult& result : results) {
        out[result.name] = {{"queries", result.queries},
                            {"frameMs", msJson(result.frameSeconds)},
                            {"rays", result.rays},
                            {"mraysPerSecond", result.mraysPerSecond()}};
    }
    std::cout << out.dump(2) << '\n';
}

void printLines(const Options& options, const PackedScene& packed, double buildSeconds,
                const std::vector<ModeResult>& results) {
    std::printf("%s: %dx%d, Embree %s, %u thread%s, BVH (high quality) built in %.1f ms\n",
                options.scene.c_str(), packed.width(), packed.height(), RTC_VERSION_STRING,
                options.threads, options.threads == 1 ? "" : "s", buildSeconds * 1e3);
    for (const ModeResult& result : results) {
        std::printf("%-7s %llu rays/frame, frame %.2f ms (median of %d), %.2f Mrays/s  [%s]\n",
                    result.name.c_str(), static_cast<unsigned long long>(result.rays),
                    result.frameSeconds.median * 1e3, options.frames, result.mraysPerSecond(),
                    result.queries.c_str());
    }
}

int run(const Options& options) {
    const Warnings warn = options.quiet ? Warnings([](const std::string&) {}) : printWarning;
    const PackedScene packed = pack(loadScene(options.scene, warn));
    Embree embree(options.threads);
    const double buildSeconds = buildScene(embree, packed);
    const Tracer tracer(packed, embree.scene());

    std::vector<ModeResult> results;
    results.push_back(
        timeFrames(tracer, options, "single", "rtcIntersect1 / rtcOccluded1", traceRow));
    if (options.packets) {
        results.push_back(timeFrames(tracer, options, "packet8", "rtcIntersect8 / rtcOccluded8",
                                     traceRowInPackets));
    }
    embree.check("tracing");
    if (options.json) {
        printJson(options, packed, buildSeconds, results);
    } else {
        printLines(options, packed, buildSeconds, results);
    }
    return kExitOk;
}

// One line on stderr, as umbra's errors (cli.md).
int fail(int status, std::string message) {
    for (char& c : message) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    std::cerr << kProgram << ": " << message << '\n';
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    Options options;
    CLI::App app{"Embree 3 single-ray queries on the rays that `umbra bench` casts", kProgram};
    app.add_option("SCENE", options.scene, "a .json scene, or a .gltf / .glb / .obj model")
        ->required();
    app.add_option("--threads", options.threads,
                   "threads of the Embree device and of the frame loop (default: every core)")
        ->check(CLI::Range(1u, 1024u))
        ->capture_default_str();
    app.add_option("--frames", options.frames, "frames counted (the median)")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    app.add_option("--warmup", options.warmup, "frames traced first and not counted")
        ->check(CLI::Range(0, 100000))
        ->capture_default_str();
    app.add_flag("--json", options.json, "print one JSON object");
    app.add_flag("-q,--quiet", options.quiet, "no warnings from the scene loader, only errors");
    app.add_flag("--packets", options.packets,
                 "also time 8-wide packets (rtcIntersect8 / rtcOccluded8), a second figure");
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& success) {  // --help
        return app.exit(success);
    } catch (const CLI::ParseError& error) {
        return fail(kExitInput, error.what());
    }

    try {
        return run(options);
    } catch (const InputError& error) {
        return fail(kExitInput, error.what());
    } catch (const EmbreeError& error) {
        return fail(kExitDevice, error.what());
    } catch (const std::bad_alloc&) {
        return fail(kExitInput, "out of memory (is the scene too large?)");
    } catch (const std::exception& error) {
        return fail(kExitDevice, std::string("internal error: ") + error.what());
    }
}
