// Fuzz target: the glTF loader (loadGltf, gltfScene), then pack() and the BVH on every model
// it accepts. The input is split at fuzz_files.h's separator: part 0 is the model, written as
// model.glb when it starts with the GLB magic "glTF", else as model.gltf; parts 1..4 are the
// files "1".."4" beside it (buffers and images, named by the seeds' URIs).
#include <cstddef>
#include <cstdint>
#include <string>

#include "base/errors.h"
#include "fuzz_files.h"
#include "pack/pack.h"
#include "scene/gltf.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto parts = umbra::fuzz::splitParts(data, size);
    const bool binary = parts[0].substr(0, 4) == "glTF";
    const auto file = umbra::fuzz::writeModelFolder(parts, binary ? "model.glb" : "model.gltf");
    try {
        const umbra::GltfModel model = umbra::loadGltf(file, [](const std::string&) {});
        (void)umbra::pack(umbra::gltfScene(model, file.string()));
    } catch (const umbra::InputError&) {
        // a refusal is the loader's answer to bad input; anything else escaping is a bug
    }
    return 0;
}
