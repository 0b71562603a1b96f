// umbra_bench_meshes [DIR]: writes the generated meshes that the scenes in scenes/bench/
// use, so that no large mesh is committed: bumpy spheres (host/scene/procedural_mesh.h) of
// 10k, 100k and 1M triangles with vertex normals, as OBJ, into DIR (default
// scenes/bench/meshes). The same build always writes the same files.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <system_error>

#include "scene/procedural_mesh.h"

namespace {

using namespace umbra;

struct MeshFile {
    const char* name;
    int triangles;
};

// The names the scenes in scenes/bench/ read.
constexpr MeshFile kMeshes[] = {
    {"bumpy-10k.obj", 10'000},
    {"bumpy-100k.obj", 100'000},
    {"bumpy-1m.obj", 1'000'000},
};

// %.9g: every float reads back as the same float.
void writeObj(const IndexedMesh& mesh, std::ostream& out) {
    char line[128];
    out << "# umbra_bench_meshes: a bumpy sphere, " << mesh.triangles.size() << " triangles\n";
    for (const vec3& p : mesh.points) {
        std::snprintf(line, sizeof(line), "v %.9g %.9g %.9g\n", p.x, p.y, p.z);
        out << line;
    }
    for (const vec3& n : mesh.normals) {
        std::snprintf(line, sizeof(line), "vn %.9g %.9g %.9g\n", n.x, n.y, n.z);
        out << line;
    }
    for (const glm::ivec3& t : mesh.triangles) {  // OBJ indices count from 1
        std::snprintf(line, sizeof(line), "f %d//%d %d//%d %d//%d\n", t.x + 1, t.x + 1, t.y + 1,
                      t.y + 1, t.z + 1, t.z + 1);
        out << line;
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc > 2 || (argc == 2 && argv[1][0] == '-')) {
        std::cerr << "usage: umbra_bench_meshes [DIR]   (default: scenes/bench/meshes)\n";
        return 2;
    }
    const std::filesystem::path folder = argc == 2 ? argv[1] : "scenes/bench/meshes";
    std::error_code error;
    std::filesystem::create_directories(folder, error);
    if (error) {
        std::cerr << "umbra_bench_meshes: " << folder.string() << ": " << error.message() << '\n';
        return 2;
    }
    for (const MeshFile& file : kMeshes) {
        const std::filesystem::path path = folder / file.name;
        // Written beside and renamed, so that a failed run leaves no truncated mesh.
        const std::filesystem::path partial = path.string() + ".partial";
        {
            std::ofstream out(partial, std::ios::binary);
            writeObj(bumpySphere(file.triangles, vec3(0.0f), 1.0f), out);
            if (!out.flush()) {
                std::cerr << "umbra_bench_meshes: cannot write " << partial.string() << '\n';
                std::filesystem::remove(partial, error);
                return 2;
            }
        }
        std::filesystem::rename(partial, path, error);
        if (error) {
            std::cerr << "umbra_bench_meshes: " << path.string() << ": " << error.message() << '\n';
            return 2;
        }
        std::cout << "wrote " << path.string() << '\n';
    }
    return 0;
}
