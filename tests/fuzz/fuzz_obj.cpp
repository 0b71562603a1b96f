// Fuzz target: the OBJ and MTL loader (parseObj), then the framing of a model on its own,
// pack() and the BVH on every model it accepts. The input is split at fuzz_files.h's
// separator: part 0 is the OBJ text; parts 1..4 are the files "1".."4" beside it (MTL files
// and textures, named by the seeds' mtllib and map_Kd).
#include <cstddef>
#include <cstdint>
#include <string>

#include "base/errors.h"
#include "fuzz_files.h"
#include "pack/pack.h"
#include "scene/framing.h"
#include "scene/mesh.h"
#include "scene/obj.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto parts = umbra::fuzz::splitParts(data, size);
    const auto file = umbra::fuzz::writeModelFolder(parts, "model.obj");
    try {
        const umbra::Mesh mesh =
            umbra::parseObj(parts[0], "fuzz.obj", file.parent_path(), [](const std::string&) {});
        umbra::Scene scene;
        umbra::addMesh(scene, mesh);
        umbra::frameModel(scene, "fuzz.obj");
        (void)umbra::pack(scene);
    } catch (const umbra::InputError&) {
        // a refusal is the loader's answer to bad input; anything else escaping is a bug
    }
    return 0;
}
