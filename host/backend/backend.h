#pragma once
// One interface for both backends (DESIGN.md "Backends"): what a backend is asked to render
// besides the scene, what it reports, and the call itself, so that no caller forks on
// which backend it holds.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "image/image.h"
#include "pack/pack.h"
#include "shaders/layout.h"

namespace umbra {

// Debug outputs of cli.md `--aov`, or the lit colour.
enum class Aov { None, Depth, Normal, Primitive, Shadow };

struct RenderSettings {
    Aov aov = Aov::None;
    // Called now and then from the calling thread with the share of the image done, 0..1.
    std::function<void(double)> progress;
    // The caller will render this same PackedScene again, its arrays unchanged (umbra
    // bench's frames): the backend may keep what it uploaded of it until then. Whatever is
    // kept is used only by a render that says keepScene too, of the same object with the same
    // arrays (address and size); a render without it drops what was kept.
    bool keepScene = false;
    // cli.md --region: only these pixels of the full image, returned as an image of the
    // region's size whose pixels are the full render's there; absent: the whole image.
    std::optional<Region> region;
};

// The pixels that `settings` asks of `scene`: its region, or the whole image. Throws
// InputError for a region that is empty or not inside the image.
Region regionOf(const PackedScene& scene, const RenderSettings& settings);

// "X,Y,W,H", as --region writes it.
std::string regionText(const Region& region);

// The gpu::kAov* constant of the shaders.
int aovConstant(Aov aov);

// What the image holds, by cli.md's --aov names: "color" for the lit colour, "depth",
// "normal", "primitive", "shadow"; and back (nothing for another name).
std::string outputName(Aov aov);
std::optional<Aov> aovNamed(std::string_view name);

// What the pixels of that output mean.
ImageKind imageKindOf(Aov aov);

// Which clock measured a time: the device's timestamp queries, the host's wall clock
// (std::chrono::steady_clock), or none, for a step that the backend does not have.
enum class Clock { None, Device, Host };

struct Timing {
    double seconds = 0.0;
    Clock clock = Clock::None;
};

// "GPU timestamps", "host wall clock", "none".
std::string clockName(Clock clock);

// What one render did and how long its steps took.
struct RenderStats {
    std::uint64_t rays = 0;  // rays traced: camera and shadow rays (umbra bench)
    Timing upload;           // the scene to the device
    Timing shader;           // the tracing: the shader's dispatches, or the CPU's pixel loop
    Timing readback;         // the image back to the host
    Timing total;            // the whole render() call, host wall clock
};

class Backend {
public:
    virtual ~Backend() = default;

    // "gpu" or "cpu", as --backend names it.
    virtual std::string name() const = 0;
    // The device that renders: the Vulkan device's name, or "cpu reference, N threads".
    virtual std::string device() const = 0;
    // The device's driver, where the backend has one ("" otherwise).
    virtual std::string driver() const { return ""; }

    // The image of shading.md for `scene`; `stats` (when given) gets what it did, with the
    // total time measured here, the same way for every backend. Throws InputError or
    // DeviceError.
    Image render(const PackedScene& scene, const RenderSettings& settings,
                 RenderStats* stats = nullptr);

protected:
    // The backend's own work: every field of `stats` but `total`.
    virtual Image renderImage(const PackedScene& scene, const RenderSettings& settings,
                              RenderStats& stats) = 0;
};

}  // namespace umbra
