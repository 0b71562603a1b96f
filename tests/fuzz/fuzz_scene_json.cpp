// Fuzz target: the JSON scene loader (parseSceneJson), then pack() and the BVH on every
// scene it accepts. Mesh files it names are looked for in an empty folder of its own.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "base/errors.h"
#include "fuzz_files.h"
#include "pack/pack.h"
#include "scene/scene_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const umbra::Scene scene = umbra::parseSceneJson(
            text, "fuzz.json", umbra::fuzz::workFolder(), [](const std::string&) {});
        (void)umbra::pack(scene);
    } catch (const umbra::InputError&) {
        // a refusal is the loader's answer to bad input; anything else escaping is a bug
    }
    return 0;
}
