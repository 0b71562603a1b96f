// The umbra executable as a process (cli.md): exit codes, one-line errors on stderr, and
// output files that exist only after a successful run; and the scene overrides that the
// commands share, applied to a Scene directly.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "cache/disk_cache.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "scene/scene.h"
#include "vulkan/shader_cache.h"
#include "cli_process.h"

namespace {

using namespace cli_test;

constexpr const char* kBadRadiusScene = R"({
  "camera": { "position": [0, 0, 5], "target": [0, 0, 0] },
  "materials": { "m": {} },
  "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": -1, "material": "m" } ]
})";

constexpr const char* kTinyScene = R"({
  "camera": { "position": [0, 0, 5], "target": [0, 0, 0], "width": 8, "height": 6 },
  "materials": { "m": { "diffuse": [1, 0, 0] } },
  "lights": [ { "type": "directional", "direction": [0, 0, -1] } ],
  "objects": [ { "type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m" } ]
})";

TEST_F(Cli, HelpListsTheCommandsAndExitsZero) {
    const Result result = run({"--help"});
    EXPECT_EQ(result.status, 0);
    EXPECT_NE(result.out.find("render"), std::string::npos);
    EXPECT_NE(result.out.find("compare"), std::string::npos);
    EXPECT_TRUE(result.err.empty());
}

TEST_F(Cli, RenderHelpListsItsFlags) {
    const Result result = run({"render", "--help"});
    EXPECT_EQ(result.status, 0);
    for (const char* flag :
         {"--backend", "--width", "--samples", "--aov", "--encoding", "--exposure", "--tone-map",
          "--max-depth", "--camera", "--scene", "--time", "--animation", "--no-cache", "-o"}) {
        EXPECT_NE(result.out.find(flag), std::string::npos) << flag;
    }
}

TEST_F(Cli, VersionPrintsTheVersion) {
    const Result result = run({"--version"});
    EXPECT_EQ(result.status, 0);
    EXPECT_NE(result.out.find("umbra 0."), std::string::npos) << result.out;
}

// Issue 15: the commands are named, in one line.
TEST_F(Cli, NoCommandIsBadUsageListingTheCommands) {
    const Result result = run({});
    expectOneLineError(result, 2, "no command given");
    EXPECT_EQ(result.err,
              "umbra: no command given; commands: render, compare, bench, devices, plan, "
              "assemble (umbra --help for more)\n");
}

TEST_F(Cli, UnknownCommandIsBadUsage) { expectOneLineError(run({"paint"}), 2, "paint"); }

TEST_F(Cli, UnknownFlagIsBadUsage) {
    expectOneLineError(run({"render", "--colour", "red"}), 2, "--colour");
    EXPECT_EQ(files().size(), 0u);
}

TEST_F(Cli, RenderWithoutASceneWritesTheDefaultScene) {
    const Result result = run({"render", "--width", "64", "--height", "48"});
    EXPECT_EQ(result.status, 0) << result.err;
    EXPECT_NE(result.out.find("default.png"), std::string::npos) << result.out;
    ASSERT_TRUE(fs::exists(folder_ / "default.png"));
    EXPECT_EQ(readFile(folder_ / "default.png").substr(1, 3), "PNG");
}

TEST_F(Cli, QuietPrintsNothing) {
    const Result result = run({"render", "--width", "16", "--height", "12", "--quiet"});
    EXPECT_EQ(result.status, 0) << result.err;
    EXPECT_TRUE(result.out.empty()) << result.out;
    EXPECT_TRUE(result.err.empty()) << result.err;
}

TEST_F(Cli, DefaultOutputIsTheScenesNameInTheCurrentFolder) {
    const fs::path scene = write("tiny.json", kTinyScene);
    const Result result = run({"render", scene.string(), "-q"});
    EXPECT_EQ(result.status, 0) << result.err;
    EXPECT_TRUE(fs::exists(folder_ / "tiny.png"));
}

TEST_F(Cli, PpmOutputHasTheSceneSize) {
    write("tiny.json", kTinyScene);
    const Result result = run({"render", "tiny.json", "-o", "out.ppm", "-q"});
    EXPECT_EQ(result.status, 0) << result.err;
    const std::string ppm = readFile(folder_ / "out.ppm");
    EXPECT_EQ(ppm.substr(0, 11), "P6\n8 6\n255\n");
    EXPECT_EQ(ppm.size(), 11u + 8 * 6 * 3);
}

TEST_F(Cli, WidthHeightOverrideTheScene) {
    write("tiny.json", kTinyScene);
    const Result result =
        run({"render", "tiny.json", "-o", "out.ppm", "--width", "5", "--height", "3", "-q"});
    EXPECT_EQ(result.status, 0) << result.err;
    EXPECT_EQ(readFile(folder_ / "out.ppm").substr(0, 11), "P6\n5 3\n255\n");
}

TEST_F(Cli, PrimitiveAovInPfmHoldsTheIndices) {
    write("tiny.json", kTinyScene);
    const Result result = run({"render", "tiny.json", "--aov", "primitive", "-o", "ids.pfm", "-q"});
    EXPECT_EQ(result.status, 0) << result.err;
    const std::string pfm = readFile(folder_ / "ids.pfm");
    const std::string header = "PF\n8 6\n-1.0\n";
    ASSERT_EQ(pfm.substr(0, header.size()), header);
    ASSERT_EQ(pfm.size(), header.size() + 8 * 6 * 3 * sizeof(float));
    // Bottom-left pixel (first in a PFM) misses the sphere: -1; the centre hits it: 0.
    float corner = 0.0f;
    std::memcpy(&corner, pfm.data() + header.size(), sizeof(float));
    EXPECT_EQ(corner, -1.0f);
    float centre = 1.0f;
    std::memcpy(&centre, pfm.data() + header.size() + (3 * 8 + 4) * 3 * sizeof(float),
                sizeof(float));
    EXPECT_EQ(centre, 0.0f);
}

// cli.md: the PFM holds the tone-mapped values, unbounded only with --tone-map none; the
// flags reach the renderers on both backends. A wall glowing 3 fills the view.
TEST_F(Cli, ToneMapAndExposureReachThePfm) {
    write("bright.json", R"({
      "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "width": 2, "height": 2},
      "materials": {"glow": {"diffuse": [0, 0, 0], "emissive": [3, 3, 3]}},
      "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "glow"}]
    })");
    const std::string header = "PF\n2 2\n-1.0\n";
    auto firstValue = [&](const std::vector<std::string>& flags) {
        std::vector<std::string> args = {"render", "bright.json", "-o", "out.pfm", "-q"};
        args.insert(args.end(), flags.begin(), flags.end());
        const Result result = run(args);
        EXPECT_EQ(result.status, 0) << result.err;
        const std::string pfm = readFile(folder_ / "out.pfm");
        float value = -1.0f;
        if (pfm.size() >= header.size() + sizeof(float)) {
            std::memcpy(&value, pfm.data() + header.size(), sizeof(float));
        }
        return value;
    };
    for (const std::string backend : {"gpu", "cpu"}) {
        EXPECT_EQ(firstValue({"--backend", backend}), 1.0f);  // clamp, the default
        EXPECT_EQ(firstValue({"--backend", backend, "--tone-map", "none"}), 3.0f);
        EXPECT_EQ(firstValue({"--backend", backend, "--tone-map", "none", "--exposure", "-1"}),
                  1.5f);
        EXPECT_EQ(firstValue({"--backend", backend, "--tone-map", "reinhard"}), 0.75f);
    }
}

TEST_F(Cli, MissingSceneFileIsBadInputAndWritesNothing) {
    expectOneLineError(run({"render", "nowhere.json"}), 2, "nowhere.json");
    EXPECT_EQ(files().size(), 0u);
}

TEST_F(Cli, InvalidSceneNamesTheJsonPathAndWritesNothing) {
    write("bad.json", kBadRadiusScene);
    expectOneLineError(run({"render", "bad.json"}), 2, "objects[0].radius");
    EXPECT_FALSE(fs::exists(folder_ / "bad.png"));
}

TEST_F(Cli, TextureThatDoesNotDecodeIsBadInputAndWritesNothing) {
    write("model.obj", "mtllib model.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    write("model.mtl", "newmtl a\nmap_Kd broken.jpg\n");
    write("broken.jpg", std::string("\xff\xd8\xff\xe0", 4) + std::string(32, '\x07'));
    expectOneLineError(run({"render", "model.obj", "-o", "out.png"}), 2,
                       "broken.jpg: cannot decode the texture");
    EXPECT_FALSE(fs::exists(folder_ / "out.png"));
}

TEST_F(Cli, RequiredGltfExtensionIsBadInputNamingIt) {
    const std::string glb = std::string(UMBRA_SOURCE_DIR) +
                            "/scenes/models/gltf/IridescenceSuzanne/glTF-Binary/IridescenceSuzanne.glb";
    expectOneLineError(run({"render", glb, "-o", "out.png"}), 2, "KHR_materials_iridescence");
    EXPECT_FALSE(fs::exists(folder_ / "out.png"));
}

TEST_F(Cli, JsonSceneWithATexturedGltfMeshRendersOnBothBackends) {
    const std::string model = std::string(UMBRA_SOURCE_DIR) +
                              "/scenes/models/gltf/BoxTextured/glTF/BoxTextured.gltf";
    write("textured.json", R"({
  "camera": { "position": [2, 1.5, 3], "target": [0, 0, 0], "width": 32, "height": 24 },
  "ambient": [1, 1, 1],
  "objects": [ { "type": "mesh", "file": ")" + model + R"(" } ]
})");
    const Result gpu = run({"compare", "textured.json"});
    EXPECT_EQ(gpu.status, 0) << gpu.out << gpu.err;
    EXPECT_NE(gpu.out.find("agree"), std::string::npos) << gpu.out;
}

TEST_F(Cli, FailureLeavesAnExistingOutputUntouched) {
    write("bad.json", kBadRadiusScene);
    write("out.png", "old");
    expectOneLineError(run({"render", "bad.json", "-o", "out.png"}), 2, "radius");
    EXPECT_EQ(readFile(folder_ / "out.png"), "old");
    EXPECT_EQ(files().size(), 2u);
}

TEST_F(Cli, NotJsonIsBadInput) {
    write("garbage.json", "this is not json");
    expectOneLineError(run({"render", "garbage.json"}), 2, "garbage.json");
}

TEST_F(Cli, EmptySceneFileIsBadInput) {
    write("empty.json", "");
    expectOneLineError(run({"render", "empty.json"}), 2, "empty.json");
}

TEST_F(Cli, InvalidGltfIsExit2) {
    write("model.gltf", "{}");
    expectOneLineError(run({"render", "model.gltf"}), 2, "model.gltf: ");
    EXPECT_EQ(files().size(), 1u);
}

constexpr const char* kQuadObj = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n";

TEST_F(Cli, RendersAnObjOnItsOwn) {
    write("quad.obj", kQuadObj);
    const Result result =
        run({"render", "quad.obj", "--backend", "cpu", "--width", "16", "--height", "12", "-q"});
    EXPECT_EQ(result.status, 0) << result.err;
    EXPECT_TRUE(result.err.empty()) << result.err;
    EXPECT_TRUE(fs::exists(folder_ / "quad.png"));  // cli.md: the model's name with .png
    // The framing camera looks at the quad's centre: the middle pixel sees it, lit (not the
    // dark grey background, 0.05 in sRGB: 63).
    ASSERT_EQ(run({"render", "quad.obj", "--backend", "cpu", "--width", "16", "--height", "12",
                   "-o", "quad.ppm", "-q"})
                  .status,
              0);
    const std::string ppm = readFile(folder_ / "quad.ppm");
    const std::string header = "P6\n16 12\n255\n";
    ASSERT_EQ(ppm.substr(0, header.size()), header);
    const auto centre = static_cast<unsigned char>(ppm[header.size() + (6 * 16 + 8) * 3]);
    const auto corner = static_cast<unsigned char>(ppm[header.size()]);
    EXPECT_EQ(corner, 63);
    EXPECT_GT(centre, 63);
}

TEST_F(Cli, BadObjIsBadInputWithItsLine) {
    write("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
    expectOneLineError(run({"render", "bad.obj", "--backend", "cpu"}), 2,
                       "bad.obj:3: face index 3 is out of range (2 vertices)");
    EXPECT_FALSE(fs::exists(folder_ / "bad.png"));
}

TEST_F(Cli, ObjWithAMissingMtlRendersWithOneWarning) {
    write("quad.obj", std::string("mtllib gone.mtl\nusemtl red\n") + kQuadObj);
    const Result result =
        run({"render", "quad.obj", "--backend", "cpu", "--width", "8", "--height", "6"});
    EXPECT_EQ(result.status, 0) << result.err;
    EXPECT_EQ(result.err.rfind("umbra: warning: quad.obj:1: ", 0), 0u) << result.err;
    EXPECT_NE(result.err.find("gone.mtl"), std::string::npos) << result.err;
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
    EXPECT_TRUE(fs::exists(folder_ / "quad.png"));
    // cli.md: --quiet prints nothing but errors.
    const Result quiet = run({"render", "quad.obj", "--backend", "cpu", "--width", "8",
                              "--height", "6", "-o", "quiet.png", "-q"});
    EXPECT_EQ(quiet.status, 0) << quiet.err;
    EXPECT_TRUE(quiet.err.empty()) << quiet.err;
}

TEST_F(Cli, UnknownOutputFormatIsBadUsage) {
    write("tiny.json", kTinyScene);
    expectOneLineError(run({"render", "tiny.json", "-o", "out.jpg"}), 2, ".jpg");
    EXPECT_FALSE(fs::exists(folder_ / "out.jpg"));
}

TEST_F(Cli, OutputIntoAMissingFolderIsBadInput) {
    write("tiny.json", kTinyScene);
    expectOneLineError(run({"render", "tiny.json", "-o", "no/such/dir/out.png"}), 2,
                       "cannot write");
    EXPECT_EQ(files().size(), 1u);
}

TEST_F(Cli, BadValuesAreBadUsage) {
    expectOneLineError(run({"render", "--width", "0"}), 2, "--width");
    expectOneLineError(run({"render", "--height", "16385"}), 2, "--height");
    expectOneLineError(run({"render", "--width", "wide"}), 2, "--width");
    expectOneLineError(run({"render", "--samples", "3"}), 2, "--samples");
    expectOneLineError(run({"render", "--samples", "0"}), 2, "--samples");
    expectOneLineError(run({"render", "--encoding", "gamma"}), 2, "--encoding");
    expectOneLineError(run({"render", "--aov", "albedo"}), 2, "--aov");
    expectOneLineError(run({"render", "--backend", "metal"}), 2, "--backend");
    EXPECT_EQ(files().size(), 0u);
}

// cli.md: --exposure, --tone-map and --max-depth on each command that renders. The
// renderers' use of the values is tested with them; here, that each command takes them.
TEST_F(Cli, ExposureToneMapAndMaxDepthAreAcceptedByRenderCompareAndBench) {
    write("tiny.json", kTinyScene);
    const std::vector<std::string> flags = {"--exposure", "-1.5",        "--tone-map",
                                            "reinhard",   "--max-depth", "8"};
    std::vector<std::string> render = {"render", "tiny.json", "--backend", "cpu",
                                       "-o",     "out.pfm",   "-q"};
    render.insert(render.end(), flags.begin(), flags.end());
    const Result rendered = run(render);
    EXPECT_EQ(rendered.status, 0) << rendered.err;
    EXPECT_TRUE(fs::exists(folder_ / "out.pfm"));

    std::vector<std::string> compare = {"compare", "tiny.json"};
    compare.insert(compare.end(), flags.begin(), flags.end());
    const Result compared = run(compare);
    EXPECT_EQ(compared.status, 0) << compared.out << compared.err;

    std::vector<std::string> bench = {"bench", "tiny.json", "--backend", "cpu", "--frames",
                                      "1",     "--warmup",  "0",         "-q"};
    bench.insert(bench.end(), flags.begin(), flags.end());
    const Result benched = run(bench);
    EXPECT_EQ(benched.status, 0) << benched.err;
}

TEST_F(Cli, EveryToneMapNameIsAccepted) {
    for (const char* name : {"clamp", "none", "reinhard", "aces", "pbrNeutral"}) {
        const Result result = run({"render", "--backend", "cpu", "--width", "4", "--height", "3",
                                   "--tone-map", name, "-o", "out.ppm", "-q"});
        EXPECT_EQ(result.status, 0) << name << ": " << result.err;
    }
}

// cli.md: a value out of the scene format's range (exposure in [-20, 20], maxDepth an
// integer in 0..8) or an unknown tone-map name is bad usage, found before anything is
// written.
TEST_F(Cli, BadExposureToneMapOrMaxDepthIsBadUsageOnEveryCommand) {
    write("tiny.json", kTinyScene);
    const std::vector<std::vector<std::string>> bad = {
        {"--exposure", "20.5"},       {"--exposure", "-21"},    {"--exposure", "nan"},
        {"--exposure", "inf"},        {"--exposure", "bright"}, {"--tone-map", "filmic"},
        {"--tone-map", "PbrNeutral"}, {"--tone-map", "ACES"},   {"--tone-map", ""},
        {"--max-depth", "9"},         {"--max-depth", "-1"},    {"--max-depth", "2.5"},
    };
    const std::vector<std::vector<std::string>> commands = {
        {"render", "tiny.json", "--backend", "cpu", "-o", "out.png"},
        {"compare", "tiny.json", "--report", "report"},
        {"bench", "tiny.json", "--backend", "cpu", "--frames", "1", "--warmup", "0"},
    };
    for (const std::vector<std::string>& command : commands) {
        for (const std::vector<std::string>& flag : bad) {
            SCOPED_TRACE(command[0] + " " + flag[0] + " " + flag[1]);
            std::vector<std::string> args = command;
            args.insert(args.end(), flag.begin(), flag.end());
            expectOneLineError(run(args), 2, flag[0]);
            EXPECT_EQ(files(), std::vector<std::string>{"tiny.json"});
        }
    }
    expectOneLineError(run({"render", "--exposure", "nan"}), 2,
                       "--exposure: nan is not a number of stops in [-20, 20]");
    expectOneLineError(run({"render", "--max-depth", "9"}), 2, "--max-depth: Value 9 not in range");
    expectOneLineError(run({"render", "--tone-map", "filmic"}), 2,
                       "--tone-map: filmic not in {clamp,none,reinhard,aces,pbrNeutral}");
}

TEST_F(Cli, BothBackendsRenderTheSameSmallImage) {
    write("tiny.json", kTinyScene);
    EXPECT_EQ(run({"render", "tiny.json", "--backend", "gpu", "-o", "gpu.ppm", "-q"}).status, 0);
    EXPECT_EQ(run({"render", "tiny.json", "--backend", "cpu", "-o", "cpu.ppm", "-q"}).status, 0);
    const std::string gpu = readFile(folder_ / "gpu.ppm");
    EXPECT_EQ(gpu.size(), 11u + 8 * 6 * 3);
    const std::string cpu = readFile(folder_ / "cpu.ppm");
    ASSERT_EQ(gpu.size(), cpu.size());
    for (std::size_t i = 0; i < gpu.size(); ++i) {  // shading.md §6: within 2 levels
        EXPECT_LE(std::abs(int(static_cast<unsigned char>(gpu[i])) -
                           int(static_cast<unsigned char>(cpu[i]))),
                  2)
            << "byte " << i;
    }
}

TEST_F(Cli, NoVulkanDriverIsExitThreeAndWritesNothing) {
    const std::string noDriver = "VK_DRIVER_FILES=/nonexistent.json VK_ICD_FILENAMES=/nonexistent.json";
    expectOneLineError(run({"render", "--width", "8", "--height", "8"}, noDriver), 3, "Vulkan");
    expectOneLineError(run({"devices"}, noDriver), 3, "Vulkan");
    EXPECT_EQ(files().size(), 0u);
    // The CPU reference needs no device.
    EXPECT_EQ(run({"render", "--backend", "cpu", "--width", "8", "--height", "8"}, noDriver).status, 0);
}

TEST_F(Cli, DeviceOutOfRangeIsBadUsage) {
    expectOneLineError(run({"render", "--device", "99", "--width", "8", "--height", "8"}), 2,
                       "--device 99");
}

TEST_F(Cli, DevicesListsLavapipe) {
    const Result result = run({"devices"});
    EXPECT_EQ(result.status, 0) << result.err;
    EXPECT_EQ(result.out.rfind("0: ", 0), 0u) << result.out;
    EXPECT_NE(result.out.find("llvmpipe"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("Vulkan 1."), std::string::npos) << result.out;
}

TEST_F(Cli, CompareAgreesAndWritesAReport) {
    const Result result = run({"compare", scenePath("default.json"), "--width", "64", "--height",
                               "48", "--report", "report"});
    EXPECT_EQ(result.status, 0) << result.out << result.err;
    EXPECT_NE(result.out.find("pixels over 2 levels: "), std::string::npos) << result.out;
    // shading.md §6: the mean is over the pixels not over 2 levels, and says so.
    EXPECT_NE(result.out.find("mean absolute difference over all channels of the "),
              std::string::npos)
        << result.out;
    EXPECT_NE(result.out.find(" pixels within 2 levels: "), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("PSNR"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("\nagree\n"), std::string::npos) << result.out;
    for (const char* name : {"gpu.png", "cpu.png", "diff.png"}) {
        EXPECT_TRUE(fs::exists(folder_ / "report" / name)) << name;
    }
}

TEST_F(Cli, CompareOfADifferentShaderDisagrees) {
    // A shader variant that darkens every lit colour: compare must notice and exit 1.
    writeDarkerShaders();
    const Result result = run({"compare", scenePath("sphere-shadow.json"), "--width", "32",
                               "--height", "24", "--shader-dir", "shaders"});
    EXPECT_EQ(result.status, 1) << result.out << result.err;
    EXPECT_NE(result.out.find("DISAGREE"), std::string::npos) << result.out;
}

TEST_F(Cli, BrokenShaderIsBadInputWithItsLine) {
    copyShaders();
    write("shaders/camera.glsl", "#error this shader is broken\n");
    expectOneLineError(run({"render", "--shader-dir", "shaders", "--width", "8"}), 2,
                       "camera.glsl:1");
    EXPECT_FALSE(fs::exists(folder_ / "default.png"));
}

TEST_F(Cli, BadShaderFlagsAreBadUsage) {
    expectOneLineError(run({"render", "--workgroup", "8"}), 2, "--workgroup");
    expectOneLineError(run({"render", "--workgroup", "0x8"}), 2, "--workgroup");
    expectOneLineError(run({"render", "--define", "1X=2"}), 2, "--define");
    expectOneLineError(run({"render", "--shader-dir", "nowhere"}), 2, "nowhere");
    EXPECT_EQ(files().size(), 0u);
}

TEST_F(Cli, VerboseReportsTheBvh) {
    const Result result = run({"render", scenePath("spot.json"), "--backend", "cpu", "--width",
                               "16", "--height", "12", "-v"});
    EXPECT_EQ(result.status, 0) << result.err;
    // spot.json: the cow's 5856 triangles, no spheres.
    EXPECT_NE(result.out.find("bvh: 5856 primitives, "), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("SAH cost"), std::string::npos) << result.out;
    // The build time in milliseconds, to a tenth.
    EXPECT_TRUE(std::regex_search(result.out, std::regex(", built in [0-9]+\\.[0-9] ms\n")))
        << result.out;
}

// An orthographic camera looking at the plane z = 0, which fills the view: every primary
// ray hits it; two lights are in front of it and one behind (which casts no shadow ray,
// shading.md §4). At 32x32 with 4 samples: 4096 primary rays and 2 x 4096 shadow rays.
constexpr const char* kBenchScene = R"({
  "camera": { "position": [0, 0, 5], "target": [0, 0, 0], "projection": "orthographic",
              "orthoHeight": 2, "width": 8, "height": 8 },
  "materials": { "m": { "diffuse": [0.5, 0.5, 0.5] } },
  "lights": [ { "type": "point", "position": [0, 0, 3] },
              { "type": "point", "position": [0, 0, -3] },
              { "type": "directional", "direction": [0, 0, -1] } ],
  "objects": [ { "type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "m" } ]
})";
constexpr std::uint64_t kBenchSceneRays = 32 * 32 * 4 * (1 + 2);

const std::vector<std::string> kTinyBench = {"--frames", "2", "--warmup", "1", "--width",
                                             "32", "--height", "32", "--samples", "4"};

std::vector<std::string> benchArgs(const fs::path& scene, std::vector<std::string> more) {
    std::vector<std::string> args = {"bench", scene.string()};
    args.insert(args.end(), kTinyBench.begin(), kTinyBench.end());
    args.insert(args.end(), more.begin(), more.end());
    return args;
}

nlohmann::json parseJson(const Result& result) {
    EXPECT_EQ(result.status, 0) << result.err;
    try {
        return nlohmann::json::parse(result.out);
    } catch (const nlohmann::json::exception& error) {
        ADD_FAILURE() << error.what() << " in: " << result.out;
        return {};
    }
}

TEST_F(Cli, BenchPrintsATableOnBothBackends) {
    const fs::path scene = write("bench.json", kBenchScene);
    for (const std::string backend : {"gpu", "cpu"}) {
        const Result result = run(benchArgs(scene, {"--backend", backend}));
        EXPECT_EQ(result.status, 0) << backend << ": " << result.err;
        for (const char* field : {"scene: ", "32x32, 4 samples", "bvh: ", "device: ",
                                  "frames: 2 per variant after 1 warm-up", "rays/frame",
                                  "Mrays/s"}) {
            EXPECT_NE(result.out.find(field), std::string::npos) << backend << ": " << field
                                                                 << " in\n" << result.out;
        }
        EXPECT_NE(result.out.find(" " + std::to_string(kBenchSceneRays) + " "),
                  std::string::npos)
            << result.out;
    }
    const Result gpu = run(benchArgs(scene, {}));
    for (const char* field : {"upload", "shader", "read-back", "baseline", "ratio",
                              "clocks: frame host wall clock, upload host wall clock, read-back "
                              "host wall clock, shader GPU timestamps"}) {
        EXPECT_NE(gpu.out.find(field), std::string::npos) << field << " in\n" << gpu.out;
    }
}

// cli.md: rays actually cast, counted by the shader and by the reference alike.
TEST_F(Cli, BenchJsonCountsTheSameRaysOnBothBackends) {
    const fs::path scene = write("bench.json", kBenchScene);
    const nlohmann::json gpu = parseJson(run(benchArgs(scene, {"--json"})));
    const nlohmann::json cpu = parseJson(run(benchArgs(scene, {"--json", "--backend", "cpu"})));
    for (const nlohmann::json& out : {gpu, cpu}) {
        ASSERT_TRUE(out.is_object());
        EXPECT_EQ(out["width"], 32);
        EXPECT_EQ(out["height"], 32);
        EXPECT_EQ(out["samples"], 4);
        EXPECT_EQ(out["frames"], 2);
        EXPECT_EQ(out["warmup"], 1);
        EXPECT_TRUE(out["device"].is_string());
        EXPECT_TRUE(out["bvh"]["buildMs"].is_number());
        ASSERT_EQ(out["variants"].size(), 1u);
        const nlohmann::json& variant = out["variants"][0];
        EXPECT_EQ(variant["rays"], kBenchSceneRays);
        EXPECT_GT(variant["frameMs"]["median"].get<double>(), 0.0);
        EXPECT_LE(variant["frameMs"]["min"].get<double>(), variant["frameMs"]["max"].get<double>());
        EXPECT_GT(variant["mraysPerSecond"].get<double>(), 0.0);
        EXPECT_EQ(variant["ratio"], 1.0);
    }
    EXPECT_EQ(gpu["backend"], "gpu");
    EXPECT_TRUE(gpu["driver"].is_string());
    for (const char* part : {"uploadMs", "shaderMs", "readbackMs"}) {
        EXPECT_TRUE(gpu["variants"][0][part]["median"].is_number()) << part;
    }
    EXPECT_EQ(cpu["backend"], "cpu");
    EXPECT_FALSE(cpu["variants"][0].contains("shaderMs"));
    // Which clock measured each time: lavapipe's queue has timestamps.
    EXPECT_EQ(gpu["variants"][0]["clocks"],
              nlohmann::json({{"frame", "host"}, {"upload", "host"}, {"shader", "device"},
                              {"readback", "host"}}));
    EXPECT_EQ(cpu["variants"][0]["clocks"], nlohmann::json({{"frame", "host"}}));
}

TEST_F(Cli, BenchRunsVariantsSideBySide) {
    const fs::path scene = write("bench.json", kBenchScene);
    const nlohmann::json out = parseJson(
        run(benchArgs(scene, {"--json", "--variant", "wide: --workgroup 16x4", "--variant",
                              "brute:--define UMBRA_BRUTE_FORCE --define UNUSED=2"})));
    ASSERT_EQ(out["variants"].size(), 3u);
    EXPECT_EQ(out["variants"][0]["name"], "baseline");
    EXPECT_EQ(out["variants"][0]["workgroup"], "8x8");
    EXPECT_EQ(out["variants"][1]["name"], "wide");
    EXPECT_EQ(out["variants"][1]["workgroup"], "16x4");
    EXPECT_EQ(out["variants"][2]["name"], "brute");
    EXPECT_EQ(out["variants"][2]["defines"],
              nlohmann::json::array({"UMBRA_BRUTE_FORCE", "UNUSED=2"}));
    EXPECT_EQ(out["variants"][2]["workgroup"], "8x8");  // from the default, not the baseline
    for (const nlohmann::json& variant : out["variants"]) {
        EXPECT_EQ(variant["rays"], kBenchSceneRays) << variant["name"];
        EXPECT_GT(variant["ratio"].get<double>(), 0.0) << variant["name"];
    }
    const Result table =
        run(benchArgs(scene, {"--variant", "wide: --workgroup 16x4"}));
    EXPECT_EQ(table.status, 0) << table.err;
    EXPECT_NE(table.out.find("interleaved"), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("wide "), std::string::npos) << table.out;
    EXPECT_NE(table.out.find("--workgroup 16x4"), std::string::npos) << table.out;
}

TEST_F(Cli, BenchBadFlagsAreOneLineErrors) {
    const fs::path scene = write("bench.json", kBenchScene);
    const auto bad = [&](std::vector<std::string> more, const std::string& fragment) {
        SCOPED_TRACE(fragment);
        expectOneLineError(run(benchArgs(scene, more)), 2, fragment);
    };
    bad({"--frames", "0"}, "--frames");
    bad({"--warmup", "-1"}, "--warmup");
    bad({"--backend", "fpga"}, "--backend");
    bad({"--bogus"}, "--bogus");
    bad({"--workgroup", "8"}, "--workgroup 8");
    bad({"--variant", "no colon here"}, "NAME: FLAGS");
    bad({"--variant", ": --workgroup 4x4"}, "NAME: FLAGS");
    bad({"--variant", "x: --bogus"}, "--variant x");
    bad({"--variant", "x: --workgroup 0x4"}, "--variant x: --workgroup 0x4");
    bad({"--variant", "x: --device 0"}, "--device is not a variant flag");
    bad({"--variant", "x: --no-cache"}, "--no-cache is not a variant flag");
    bad({"--variant", "x: --workgroup 4x4", "--variant", "x: --workgroup 2x2"}, "used twice");
    bad({"--variant", "baseline: --workgroup 4x4"}, "used twice");
    bad({"--variant", "x: --workgroup 4x4", "--backend", "cpu"}, "--backend gpu only");
    expectOneLineError(run({"bench"}), 2, "SCENE");
    expectOneLineError(run({"bench", "missing.json"}), 2, "missing.json");
}

// ---- The start-up cache (README "Start-up cache") ----------------------------------------

// The cache files of `folder`, by name, sorted; temporary files included, so that a test
// sees any left behind.
std::vector<std::string> cacheFiles(const fs::path& folder) {
    std::vector<std::string> names;
    if (!fs::exists(folder)) return names;
    for (const auto& entry : fs::directory_iterator(folder)) {
        names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

bool startsWith(const std::string& text, const std::string& prefix) {
    return text.rfind(prefix, 0) == 0;
}

// What one render on lavapipe leaves in the cache (README "Start-up cache"): the pipeline
// cache, the SPIR-V, and the SPIR-V specialized to the scene's shape; nothing else (no
// "….tmp-XXXXXX").
void expectOneRendersEntries(const std::vector<std::string>& names) {
    ASSERT_EQ(names.size(), 3u);
    EXPECT_TRUE(startsWith(names[0], "pipeline-")) << names[0];
    EXPECT_TRUE(startsWith(names[1], "spirv-")) << names[1];
    EXPECT_TRUE(startsWith(names[2], "spirv-")) << names[2];
}

TEST_F(Cli, NoCacheOnRenderCompareAndBenchWritesNothingIntoTheCacheFolder) {
    const fs::path cache = folder_ / "cache";
    const std::string environment = "UMBRA_CACHE_DIR=" + quote(cache.string());
    const fs::path scene = write("bench.json", kBenchScene);
    const std::vector<std::string> small = {"--width", "8", "--height", "6"};
    const auto with = [&](std::vector<std::string> args) {
        args.insert(args.end(), small.begin(), small.end());
        return args;
    };
    const Result render = run(with({"render", "-q", "--no-cache"}), environment);
    EXPECT_EQ(render.status, 0) << render.err;
    const Result compare = run(with({"compare", "--no-cache"}), environment);
    EXPECT_EQ(compare.status, 0) << compare.err;
    const Result bench = run(benchArgs(scene, {"--no-cache"}), environment);
    EXPECT_EQ(bench.status, 0) << bench.err;
    EXPECT_FALSE(fs::exists(cache));

    const Result cached = run(with({"render", "-q"}), environment);
    EXPECT_EQ(cached.status, 0) << cached.err;
    expectOneRendersEntries(cacheFiles(cache));
}

// A render from a warm cache, and one from a cache whose every file is damaged, give the
// image of a cold one, silently; the damaged files are whole again afterwards.
TEST_F(Cli, WarmAndDamagedCachesGiveTheSameImage) {
    const fs::path cache = folder_ / "cache";
    const std::string environment = "UMBRA_CACHE_DIR=" + quote(cache.string());
    const auto render = [&](const std::string& output) {
        const Result result =
            run({"render", "-q", "--width", "20", "--height", "14", "-o", output}, environment);
        EXPECT_EQ(result.status, 0) << result.err;
        EXPECT_EQ(result.out + result.err, "");
        return readFile(folder_ / output);
    };
    const std::string cold = render("cold.ppm");
    const std::vector<std::string> names = cacheFiles(cache);
    ASSERT_NO_FATAL_FAILURE(expectOneRendersEntries(names));
    std::vector<std::string> whole;
    for (const std::string& name : names) whole.push_back(readFile(cache / name));
    EXPECT_EQ(render("warm.ppm"), cold);
    for (std::size_t i = 0; i < names.size(); ++i) {
        write("cache/" + names[i], whole[i].substr(0, whole[i].size() / 2) + "garbage");
    }
    EXPECT_EQ(render("damaged.ppm"), cold);
    EXPECT_EQ(cacheFiles(cache), names);
    for (std::size_t i = 0; i < names.size(); ++i) {
        EXPECT_EQ(readFile(cache / names[i]), whole[i]) << names[i];
    }
}

// A cache that cannot be used (UMBRA_CACHE_DIR names a file, or a folder below one) is not
// used: the render succeeds and says nothing about it.
TEST_F(Cli, AnUnusableCacheFolderStillRendersSilently) {
    write("file", "not a folder");
    for (const std::string folder : {"file", "file/cache"}) {
        const Result result = run({"render", "--width", "8", "--height", "6", "-o", "out.ppm"},
                                  "UMBRA_CACHE_DIR=" + quote((folder_ / folder).string()));
        EXPECT_EQ(result.status, 0) << folder << ": " << result.err;
        EXPECT_EQ(result.err, "") << folder;
        EXPECT_TRUE(startsWith(result.out, "wrote out.ppm")) << result.out;
        EXPECT_TRUE(fs::exists(folder_ / "out.ppm"));
        fs::remove(folder_ / "out.ppm");
    }
    EXPECT_EQ(readFile(folder_ / "file"), "not a folder");
}

// Three processes rendering at once into one cold cache all store the same three entries:
// what is left is one whole entry each, no temporary file, and a hit for the next compile.
TEST_F(Cli, ProcessesStoringAtOnceLeaveWholeEntries) {
    const fs::path cache = folder_ / "cache";
    std::string command =
        "cd " + quote(folder_.string()) + " && export ASAN_OPTIONS=" +
        "detect_leaks=0:abort_on_error=1 UMBRA_CACHE_DIR=" + quote(cache.string()) + " && (";
    for (const char* output : {"a.ppm", "b.ppm", "c.ppm"}) {
        command +=
            quote(UMBRA_EXECUTABLE) + " render -q --width 16 --height 12 -o " + output + " & ";
    }
    command += "wait) 2> stderr.txt";
    ASSERT_EQ(std::system(command.c_str()), 0);
    EXPECT_EQ(readFile(folder_ / "stderr.txt"), "");
    const std::string image = readFile(folder_ / "a.ppm");
    EXPECT_FALSE(image.empty());
    EXPECT_EQ(readFile(folder_ / "b.ppm"), image);
    EXPECT_EQ(readFile(folder_ / "c.ppm"), image);

    expectOneRendersEntries(cacheFiles(cache));
    const umbra::DiskCache disk(cache);
    const umbra::CachedSpirv again =
        umbra::compileComputeShaderCached(umbra::ShaderSources(), "raytrace.comp", {}, &disk);
    EXPECT_TRUE(again.hit);
    EXPECT_EQ(again.spirv,
              umbra::compileComputeShader(umbra::ShaderSources(), "raytrace.comp", {}));
}

// The scenes of scenes/bench/ that need no generated mesh (README "Benchmarks"), small.
TEST_F(Cli, BenchScenesRun) {
    for (const char* scene : {"bench/spheres.json", "bench/toycar.json"}) {
        const Result result =
            run({"bench", scenePath(scene), "--backend", "cpu", "--frames", "1", "--warmup", "0",
                 "--width", "16", "--height", "9", "-q", "--json"});
        const nlohmann::json out = parseJson(result);
        EXPECT_EQ(out["width"], 16) << scene;
        EXPECT_EQ(out["primitives"]["lights"], 2) << scene;
    }
}

// ---- SceneOverrides (host/cli/common.cpp): the flags as each command parses and applies them

// Parses `args` as a command that has only the scene overrides, and applies them to `scene`.
umbra::Scene overridden(std::vector<std::string> args, umbra::Scene scene = {}) {
    CLI::App command;
    umbra::cli::SceneOverrides overrides;
    overrides.addTo(command);
    std::reverse(args.begin(), args.end());  // CLI11 takes the vector last argument first
    command.parse(args);
    overrides.applyTo(scene);
    return scene;
}

TEST(SceneOverrides, ExposureToneMapAndMaxDepthReachTheScene) {
    const umbra::Scene scene =
        overridden({"--exposure", "-1.5", "--tone-map", "reinhard", "--max-depth", "0"});
    EXPECT_EQ(scene.exposure, -1.5f);
    EXPECT_EQ(scene.toneMap, umbra::ToneMap::Reinhard);
    EXPECT_EQ(scene.maxDepth, 0);
}

TEST(SceneOverrides, EachToneMapNameGivesItsToneMap) {
    using umbra::ToneMap;
    const std::pair<const char*, ToneMap> names[] = {{"clamp", ToneMap::Clamp},
                                                     {"none", ToneMap::None},
                                                     {"reinhard", ToneMap::Reinhard},
                                                     {"aces", ToneMap::Aces},
                                                     {"pbrNeutral", ToneMap::PbrNeutral}};
    umbra::Scene start;
    start.toneMap = ToneMap::Aces;  // so that "clamp", the default, is seen to be set
    for (const auto& [name, toneMap] : names) {
        EXPECT_EQ(overridden({"--tone-map", name}, start).toneMap, toneMap) << name;
    }
}

TEST(SceneOverrides, TheRangesIncludeTheirEnds) {
    EXPECT_EQ(overridden({"--exposure", "-20"}).exposure, -20.0f);
    EXPECT_EQ(overridden({"--exposure", "20"}).exposure, 20.0f);
    EXPECT_EQ(overridden({"--exposure", "0.25"}).exposure, 0.25f);
    EXPECT_EQ(overridden({"--max-depth", "8"}).maxDepth, 8);
    umbra::Scene start;
    start.maxDepth = 3;
    EXPECT_EQ(overridden({"--max-depth", "0"}, start).maxDepth, 0);
}

TEST(SceneOverrides, WithoutTheFlagsTheScenesValuesStay) {
    umbra::Scene start;
    start.exposure = 2.0f;
    start.toneMap = umbra::ToneMap::PbrNeutral;
    start.maxDepth = 6;
    const umbra::Scene scene = overridden({"--width", "7"}, start);
    EXPECT_EQ(scene.camera.width, 7);
    EXPECT_EQ(scene.exposure, 2.0f);
    EXPECT_EQ(scene.toneMap, umbra::ToneMap::PbrNeutral);
    EXPECT_EQ(scene.maxDepth, 6);
}

TEST(SceneOverrides, OutOfRangeOrUnknownValuesAreParseErrors) {
    const std::vector<std::vector<std::string>> bad = {
        {"--exposure", "20.001"}, {"--exposure", "-20.5"}, {"--exposure", "nan"},
        {"--exposure", "-inf"},   {"--exposure", "1e40"},  {"--exposure", "2stops"},
        {"--tone-map", "filmic"}, {"--tone-map", "Clamp"}, {"--tone-map", "pbrneutral"},
        {"--max-depth", "9"},     {"--max-depth", "-1"},   {"--max-depth", "1.0"},
    };
    for (const std::vector<std::string>& args : bad) {
        EXPECT_THROW(overridden(args), CLI::ParseError) << args[0] << " " << args[1];
    }
}

TEST(SceneOverrides, AnUncheckedToneMapNameIsInputError) {
    umbra::cli::SceneOverrides overrides;  // not parsed: no CLI11 check ran
    overrides.toneMap = "filmic";
    umbra::Scene scene;
    EXPECT_THROW(overrides.applyTo(scene), umbra::InputError);
}

TEST_F(Cli, EveryShippedSceneRenders) {
    for (const auto& entry : fs::directory_iterator(UMBRA_SOURCE_DIR "/scenes")) {
        if (entry.path().extension() != ".json") continue;
        const Result result = run({"render", entry.path().string(), "-o", "out.png", "--width",
                                   "32", "--height", "24", "-q", "--backend", "cpu"});
        EXPECT_EQ(result.status, 0) << entry.path() << ": " << result.err;
    }
}

// ---- glTF choices: --camera, --scene (cli.md), --time, --animation (README) ----------------

std::string gltfModel(const std::string& path) {
    return std::string(UMBRA_SOURCE_DIR) + "/scenes/models/gltf/" + path;
}

// The floats of a PFM after its header (three per pixel, bottom row first).
std::vector<float> pfmValues(const std::string& pfm) {
    std::size_t at = 0;
    for (int lines = 0; lines < 3 && at != std::string::npos; ++lines) at = pfm.find('\n', at) + 1;
    std::vector<float> values((pfm.size() - at) / sizeof(float));
    std::memcpy(values.data(), pfm.data() + at, values.size() * sizeof(float));
    return values;
}

TEST_F(Cli, GltfCameraChoiceReachesTheImage) {
    // Cameras.gltf: camera 0 perspective, camera 1 orthographic, both at (0.5, 0.5, 3).
    const std::string file = gltfModel("Cameras/glTF/Cameras.gltf");
    const auto depth = [&](const std::vector<std::string>& choice) {
        std::vector<std::string> args = {"render", file,      "--backend", "cpu", "--aov",
                                         "depth",  "--width", "16",        "--height", "16",
                                         "-o",     "d.pfm",   "-q"};
        args.insert(args.end(), choice.begin(), choice.end());
        const Result result = run(args);
        EXPECT_EQ(result.status, 0) << result.err;
        return readFile(folder_ / "d.pfm");
    };
    const std::string first = depth({});
    ASSERT_FALSE(first.empty());
    EXPECT_EQ(depth({"--camera", "0"}), first);
    EXPECT_NE(depth({"--camera", "1"}), first);
}

TEST_F(Cli, GltfSceneChoiceReachesTheImage) {
    // MultipleScenes.gltf: scene 0 is one triangle, scene 1 (the default) a quad of two.
    const std::string file = gltfModel("MultipleScenes/glTF/MultipleScenes.gltf");
    const auto largestPrimitive = [&](const std::vector<std::string>& choice) {
        std::vector<std::string> args = {"render", file,      "--backend", "cpu", "--aov",
                                         "primitive", "--width", "16", "--height", "16",
                                         "-o",     "ids.pfm", "-q"};
        args.insert(args.end(), choice.begin(), choice.end());
        const Result result = run(args);
        EXPECT_EQ(result.status, 0) << result.err;
        const std::vector<float> ids = pfmValues(readFile(folder_ / "ids.pfm"));
        return ids.empty() ? -2.0f : *std::max_element(ids.begin(), ids.end());
    };
    EXPECT_EQ(largestPrimitive({}), 1.0f);
    EXPECT_EQ(largestPrimitive({"--scene", "1"}), 1.0f);
    EXPECT_EQ(largestPrimitive({"--scene", "0"}), 0.0f);
}

TEST_F(Cli, GltfChoicesTheFileLacksAreBadUsageNamingHowMany) {
    expectOneLineError(run({"render", gltfModel("Cameras/glTF/Cameras.gltf"), "--camera", "2"}), 2,
                       "--camera 2: scene 0 has 2 cameras (0 to 1)");
    expectOneLineError(
        run({"render", gltfModel("MultipleScenes/glTF/MultipleScenes.gltf"), "--scene", "2"}), 2,
        "--scene 2: the file has 2 scenes (0 to 1)");
    expectOneLineError(run({"render", gltfModel("Fox/glTF/Fox.gltf"), "--time", "1",
                            "--animation", "3"}),
                       2, "--animation 3: the file has 3 animations (0 to 2)");
    expectOneLineError(run({"render", gltfModel("Cameras/glTF/Cameras.gltf"), "--time", "0"}), 2,
                       "--animation 0: the file has 0 animations");
    expectOneLineError(run({"render", gltfModel("Cameras/glTF/Cameras.gltf"), "--camera", "-1"}),
                       2, "--camera");
    EXPECT_TRUE(files().empty());
}

TEST_F(Cli, GltfChoicesAreBadUsageForOtherInputs) {
    write("tiny.json", kTinyScene);
    write("quad.obj", kQuadObj);
    expectOneLineError(run({"render", "tiny.json", "--camera", "0"}), 2,
                       "--camera 0: only for a .gltf or .glb file rendered on its own");
    expectOneLineError(run({"render", "quad.obj", "--scene", "0"}), 2,
                       "--scene 0: only for a .gltf or .glb file");
    expectOneLineError(run({"compare", "tiny.json", "--time", "1"}), 2, "--time: only for a .gltf");
    expectOneLineError(run({"render", "--scene", "0"}), 2, "not the built-in default scene");
    EXPECT_FALSE(fs::exists(folder_ / "tiny.png"));
    EXPECT_FALSE(fs::exists(folder_ / "quad.png"));
}

TEST_F(Cli, TimeMustBeFiniteAndAnimationNeedsIt) {
    const std::string fox = gltfModel("Fox/glTF/Fox.gltf");
    for (const char* bad : {"nan", "inf", "-inf", "1e999", "soon", ""}) {
        expectOneLineError(run({"render", fox, "--time", bad}), 2, "--time");
    }
    expectOneLineError(run({"render", fox, "--animation", "1"}), 2, "--animation requires --time");
    EXPECT_TRUE(files().empty());
}

TEST_F(Cli, AnimationTimePosesTheFox) {
    // Fox.gltf: a skinned fox; animation 2 ("Run") at 0.3 s is not its static pose, and two
    // times clamped past the end of the animation give the same image.
    const std::string fox = gltfModel("Fox/glTF/Fox.gltf");
    const auto image = [&](const std::vector<std::string>& pose) {
        std::vector<std::string> args = {"render",   fox, "--backend", "cpu", "--width", "24",
                                         "--height", "18", "-o",       "fox.pfm", "-q"};
        args.insert(args.end(), pose.begin(), pose.end());
        const Result result = run(args);
        EXPECT_EQ(result.status, 0) << result.err;
        return readFile(folder_ / "fox.pfm");
    };
    const std::string still = image({});
    ASSERT_FALSE(still.empty());
    const std::string running = image({"--time", "0.3", "--animation", "2"});
    EXPECT_NE(running, still);
    EXPECT_EQ(image({"--time", "1000", "--animation", "2"}),
              image({"--time", "2000", "--animation", "2"}));
}

// ---- Issue 15: what a new user hits -------------------------------------------------------

// An unknown flag is named alone, not with the scene after it, with the nearest flag of that
// command when one is close.
TEST_F(Cli, UnknownFlagIsNamedAloneWithTheNearestFlagOfItsCommand) {
    const std::pair<std::vector<std::string>, std::string> cases[] = {
        {{"render", "--widht", "100", "Box.gltf"}, "--widht (did you mean --width?)"},
        {{"render", "Box.gltf", "--widht=100"}, "--widht (did you mean --width?)"},
        {{"render", "-width", "100"}, "-width (did you mean --width?)"},
        {{"render", "--tonemap", "aces"}, "--tonemap (did you mean --tone-map?)"},
        {{"render", "--colour", "red"}, "--colour"},  // nothing close
        {{"render", "-x"}, "-x"},                     // not -o, -q or -v
        {{"compare", "--reprot", "out"}, "--reprot (did you mean --report?)"},
        {{"compare", "--max-ovre", "0.1"}, "--max-ovre (did you mean --max-over?)"},
        {{"bench", "--frams", "3", "scene.json"}, "--frams (did you mean --frames?)"},
        {{"bench", "--frams", "3"}, "--frams (did you mean --frames?)"},  // before "SCENE is required"
        {{"--versoin"}, "--versoin (did you mean --version?)"},
    };
    for (const auto& [args, named] : cases) {
        const Result result = run(args);
        expectOneLineError(result, 2, named);
        EXPECT_EQ(result.err, "umbra: unknown flag " + named + "\n") << args.back();
    }
    expectOneLineError(run({"render", "a.json", "b.json"}), 2, "unexpected argument b.json");
    EXPECT_TRUE(files().empty());
}

TEST_F(Cli, HelpSaysEveryKindOfScene) {
    for (const char* command : {"render", "compare", "bench"}) {
        const Result result = run({command, "--help"});
        EXPECT_EQ(result.status, 0) << command;
        EXPECT_NE(result.out.find("a .json scene, or a .gltf / .glb / .obj model"),
                  std::string::npos)
            << command << ":\n"
            << result.out;
    }
}

TEST_F(Cli, AFolderAsSceneIsBadInputSayingSo) {
    fs::create_directories(folder_ / "scenes");
    fs::create_directories(folder_ / "box.gltf");
    for (const std::string command : {"render", "compare", "bench"}) {
        for (const std::string scene : {"scenes", "box.gltf"}) {
            const Result result = run({command, scene});
            expectOneLineError(result, 2, scene + ": cannot read: is a directory");
        }
    }
    expectOneLineError(run({"render", "nowhere"}), 2, "nowhere: cannot read: No such file");
}

// cli.md: an output that cannot be written is found before rendering: before the scene is
// even read (bad.json's error would name its radius).
TEST_F(Cli, AnOutputThatCannotBeWrittenIsBadUsageBeforeRendering) {
    write("bad.json", kBadRadiusScene);
    write("file", "not a folder");
    fs::create_directories(folder_ / "folder.png");
    fs::create_directories(folder_ / "plain");
    const std::pair<std::string, std::string> cases[] = {
        {"missing/out.png", "cannot write missing/out.png: missing: no such folder"},
        {"file/out.png", "cannot write file/out.png: file: not a folder"},
        {"folder.png", "cannot write folder.png: is a folder"},
        // A folder without an extension is named as a folder, not as an unknown format.
        {"plain", "cannot write plain: is a folder"},
    };
    for (const auto& [output, message] : cases) {
        const Result result = run({"render", "bad.json", "-o", output});
        expectOneLineError(result, 2, message);
        EXPECT_EQ(result.out, "");
    }
    EXPECT_EQ(files().size(), 4u);
}

// README: --report DIR is made if missing, with its parents; a file there, or above it, is
// bad usage before anything is rendered or printed.
TEST_F(Cli, CompareReportIntoAFileIsBadUsageBeforeRendering) {
    write("report.txt", "a file");
    for (const std::string report : {"report.txt", "report.txt/sub"}) {
        const Result result = run({"compare", "--width", "8", "--height", "6", "--report", report});
        expectOneLineError(result, 2, "cannot write " + report + ": ");
        EXPECT_EQ(result.out, "") << report;
    }
    EXPECT_EQ(readFile(folder_ / "report.txt"), "a file");
    const Result made =
        run({"compare", "--width", "8", "--height", "6", "--report", "new/nested/report"});
    EXPECT_EQ(made.status, 0) << made.err;
    EXPECT_TRUE(fs::exists(folder_ / "new/nested/report/diff.png"));
}

// The figures of the text: the time of the shader and the whole run, each labelled, to three
// significant figures.
TEST_F(Cli, RenderLabelsEveryNumberOfItsLastLine) {
    const Result result = run({"render", "--width", "16", "--height", "12", "-o", "out.ppm"});
    EXPECT_EQ(result.status, 0) << result.err;
    const std::regex line(
        R"(wrote out\.ppm \(16x12, 4 samples, .+, shader ([0-9.e-]+) s \(GPU timestamps\), total ([0-9.]+) s\)\n)");
    std::smatch match;
    ASSERT_TRUE(std::regex_match(result.out, match, line)) << result.out;
    for (const std::string& number : {match[1].str(), match[2].str()}) {
        const std::size_t first = number.find_first_not_of("0.");
        const std::string significant = number.substr(first, number.find('e') - first);
        EXPECT_LE(std::count_if(significant.begin(), significant.end(), ::isdigit), 3) << number;
    }
    const Result cpu = run({"render", "--backend", "cpu", "--width", "16", "--height", "12"});
    EXPECT_NE(cpu.out.find(" threads, total "), std::string::npos) << cpu.out;
}

// README: a flag the backend does not use is said in one warning line, not an error.
TEST_F(Cli, FlagsTheBackendDoesNotUseAreWarnedAbout) {
    const std::vector<std::string> small = {"--width", "8", "--height", "6", "-o", "out.ppm"};
    const auto render = [&](std::vector<std::string> args) {
        args.insert(args.begin(), "render");
        args.insert(args.end(), small.begin(), small.end());
        const Result result = run(args);
        EXPECT_EQ(result.status, 0) << result.err;
        return result.err;
    };
    EXPECT_EQ(render({"--threads", "2"}),
              "umbra: warning: --threads is not used by --backend gpu, ignored\n");
    EXPECT_EQ(render({"--backend", "cpu", "--define", "X=1", "--workgroup", "16x8"}),
              "umbra: warning: --define, --workgroup are not used by --backend cpu, ignored\n");
    EXPECT_EQ(render({"--backend", "cpu", "--device", "0", "--shader-dir", "x", "--no-cache"}),
              "umbra: warning: --device, --shader-dir, --no-cache are not used by --backend cpu, "
              "ignored\n");
    EXPECT_EQ(render({"--backend", "cpu", "--no-cache", "-q"}), "");
    EXPECT_EQ(render({"--backend", "cpu", "--threads", "2"}), "");
    EXPECT_EQ(render({"--workgroup", "16x8"}), "");

    const fs::path scene = write("bench.json", kBenchScene);
    const Result cpu = run(benchArgs(scene, {"--backend", "cpu", "--workgroup", "4x4"}));
    EXPECT_EQ(cpu.status, 0) << cpu.err;
    EXPECT_EQ(cpu.err, "umbra: warning: --workgroup is not used by --backend cpu, ignored\n");
    const Result gpu = run(benchArgs(scene, {"--threads", "1", "--json"}));
    EXPECT_EQ(gpu.status, 0) << gpu.err;
    EXPECT_EQ(gpu.err, "umbra: warning: --threads is not used by --backend gpu, ignored\n");
    EXPECT_TRUE(nlohmann::json::parse(gpu.out).is_object());  // stdout stays JSON
}

// The text's figures, read back: "pixels over 2 levels: K of N (P%, at most B%)" and so on.
struct CompareText {
    std::size_t over = 0, pixels = 0, within = 0;
    double share = 0.0, maxShare = 0.0, mad = 0.0, maxMad = 0.0;
    int largest = 0;
    std::optional<double> psnr;  // none for "inf"
    bool agree = false;
};

CompareText parseCompareText(const std::string& out) {
    const std::regex figures(
        R"(pixels over 2 levels: (\d+) of (\d+) \(([0-9.]+)%, at most ([0-9.]+)%\)
largest difference: (\d+) levels
mean absolute difference over all channels of the (\d+) pixels within 2 levels: ([0-9.]+) levels \(below ([0-9.]+)\)
PSNR: (inf|[0-9.]+) dB
[^\n]*
(agree|DISAGREE)
)");
    std::smatch m;
    CompareText text;
    EXPECT_TRUE(std::regex_search(out, m, figures)) << out;
    if (m.empty()) return text;
    text.over = std::stoul(m[1]);
    text.pixels = std::stoul(m[2]);
    text.share = std::stod(m[3]) / 100.0;
    text.maxShare = std::stod(m[4]) / 100.0;
    text.largest = std::stoi(m[5]);
    text.within = std::stoul(m[6]);
    text.mad = std::stod(m[7]);
    text.maxMad = std::stod(m[8]);
    if (m[9] != "inf") text.psnr = std::stod(m[9]);
    text.agree = m[10] == "agree";
    return text;
}

// shading.md §6's figures as one JSON object, the same as the text's.
TEST_F(Cli, CompareJsonHasTheFiguresOfTheText) {
    writeDarkerShaders();  // figures that are not all 0
    const std::vector<std::string> args = {"compare",  scenePath("sphere-shadow.json"),
                                           "--width",  "32",
                                           "--height", "24",
                                           "--shader-dir", "shaders",
                                           "--max-over", "0.5",
                                           "--max-mad", "30"};
    const Result textRun = run(args);
    std::vector<std::string> jsonArgs = args;
    jsonArgs.push_back("--json");
    const Result jsonRun = run(jsonArgs);
    EXPECT_EQ(jsonRun.status, textRun.status) << jsonRun.err;
    const CompareText text = parseCompareText(textRun.out);
    nlohmann::json json;
    ASSERT_NO_THROW(json = nlohmann::json::parse(jsonRun.out)) << jsonRun.out;
    EXPECT_EQ(json["width"], 32);
    EXPECT_EQ(json["height"], 24);
    EXPECT_EQ(json["pixels"], 32 * 24);
    EXPECT_EQ(json["pixels"], text.pixels);
    EXPECT_EQ(json["pixelsOverTwo"], text.over);
    EXPECT_GT(text.over, 0u);
    EXPECT_NEAR(json["shareOverTwo"].get<double>(), text.share, 1e-6);
    EXPECT_EQ(json["largestDifference"], text.largest);
    EXPECT_EQ(json["pixelsWithinTwo"], text.within);
    EXPECT_NEAR(json["meanAbsoluteDifference"].get<double>(), text.mad, 1e-4);
    ASSERT_TRUE(text.psnr.has_value());
    EXPECT_NEAR(json["psnr"].get<double>(), *text.psnr, 1e-4);
    EXPECT_EQ(json["bound"], nlohmann::json({{"levels", 2}, {"maxOver", 0.5}, {"maxMad", 30.0}}));
    EXPECT_DOUBLE_EQ(text.maxShare, 0.5);
    EXPECT_DOUBLE_EQ(text.maxMad, 30.0);
    EXPECT_EQ(json["agree"], text.agree);
    EXPECT_EQ(json["agree"], textRun.status == 0);
    EXPECT_TRUE(json["gpu"].is_string());
    EXPECT_EQ(json["scene"], scenePath("sphere-shadow.json"));
}

// --max-over and --max-mad state the bound: tight enough, the default scene (which agrees
// under shading.md §6) disagrees; loose enough, a shader that halves every colour agrees.
TEST_F(Cli, CompareBoundsDecideAgreement) {
    const std::vector<std::string> small = {"compare", "--width", "32", "--height", "24"};
    const auto compare = [&](const std::vector<std::string>& more) {
        std::vector<std::string> args = small;
        args.insert(args.end(), more.begin(), more.end());
        return run(args);
    };
    EXPECT_EQ(compare({}).status, 0);
    const Result tight = compare({"--max-over", "0", "--max-mad", "0", "--json"});
    EXPECT_EQ(tight.status, 1) << tight.err;
    EXPECT_EQ(nlohmann::json::parse(tight.out)["agree"], false) << tight.out;
    EXPECT_NE(compare({"--max-mad", "0"}).out.find("(below 0.0000)\nPSNR"), std::string::npos);

    writeDarkerShaders();
    const std::vector<std::string> darker = {"--shader-dir", "shaders"};
    EXPECT_EQ(compare(darker).status, 1);
    std::vector<std::string> loose = darker;
    for (const char* flag : {"--max-over", "1", "--max-mad", "255"}) loose.push_back(flag);
    const Result agrees = compare(loose);
    EXPECT_EQ(agrees.status, 0) << agrees.out << agrees.err;
    EXPECT_NE(agrees.out.find("\nagree\n"), std::string::npos) << agrees.out;

    for (const auto& [flag, value] : std::vector<std::pair<std::string, std::string>>{
             {"--max-over", "-0.1"}, {"--max-over", "nan"}, {"--max-over", "2"},
             {"--max-mad", "-1"}, {"--max-mad", "nan"}, {"--max-mad", "inf"}}) {
        expectOneLineError(compare({flag, value}), 2, flag + ": " + value + " is not ");
    }
}

using umbra::cli::secondsLeft;
using umbra::cli::secondsText;

// The progress line's estimate (progress.h), as a pure function: the rate from the first
// report, not from before it.
TEST(CliProgress, TheEstimateIsFromTheWorkDoneSinceTheFirstReport) {
    // The first tile reported 10% after 1 s of set-up; 40% more took 2 s more: 0.2 per
    // second, so the last 50% takes 2.5 s (from the start it would be 50% in 3 s: 3 s left).
    EXPECT_DOUBLE_EQ(secondsLeft({0.1, 1.0}, {0.5, 3.0}).value(), 2.5);
    // The issue's render: 1 s of pipeline creation, then 8% a tile every 0.02 s.
    EXPECT_NEAR(secondsLeft({0.08, 1.0}, {0.16, 1.02}).value(), 0.84 * 0.02 / 0.08, 1e-12);
    EXPECT_DOUBLE_EQ(secondsLeft({0.25, 1.0}, {1.0, 2.0}).value(), 0.0);
}

TEST(CliProgress, NoEstimateBeforeThereIsARate) {
    EXPECT_FALSE(secondsLeft({0.1, 1.0}, {0.1, 1.0}).has_value());  // the first report itself
    EXPECT_FALSE(secondsLeft({0.1, 1.0}, {0.1, 2.0}).has_value());  // no progress since
    EXPECT_FALSE(secondsLeft({0.1, 1.0}, {0.2, 1.0}).has_value());  // no time since
}

TEST(CliProgress, SecondsAreShownToThreeSignificantFigures) {
    EXPECT_EQ(secondsText(0.842625), "0.843 s");
    EXPECT_EQ(secondsText(1.23286), "1.23 s");
    EXPECT_EQ(secondsText(0.0123456), "0.0123 s");
    EXPECT_EQ(secondsText(13.76), "13.8 s");
    EXPECT_EQ(secondsText(2.0), "2 s");
    EXPECT_EQ(secondsText(1234.4), "1234 s");
}

}  // namespace
