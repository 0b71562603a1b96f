// README "More than one machine": `umbra plan` prints the tasks, `render --region` writes a
// part and its sidecar, `umbra assemble` puts the parts together; assembled regions equal
// the full render byte for byte on the CPU reference and within shading.md §6 on the GPU.
#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "cli_process.h"

namespace cli_test {
namespace {

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> result;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) result.push_back(line);
    return result;
}

// "--region X,Y,W,H" or "--time T" words of one plan line.
std::vector<std::string> words(const std::string& line) {
    std::vector<std::string> result;
    std::istringstream in(line);
    for (std::string word; in >> word;) result.push_back(word);
    return result;
}

// The bytes after a binary PPM's header (P6, width, height, 255).
std::string ppmPixels(const std::string& ppm) {
    std::size_t at = 0;
    for (int field = 0; field < 4; ++field) at = ppm.find_first_of(" \n", at) + 1;
    return ppm.substr(at);
}

// shading.md §6 on two 8-bit images of one size: pixels more than 2 levels apart.
std::size_t pixelsOverTwo(const std::string& a, const std::string& b) {
    EXPECT_EQ(a.size(), b.size());
    std::size_t over = 0;
    for (std::size_t i = 0; i + 2 < std::min(a.size(), b.size()); i += 3) {
        bool differs = false;
        for (std::size_t c = 0; c < 3; ++c)
            differs |= std::abs(int(static_cast<unsigned char>(a[i + c])) -
                                int(static_cast<unsigned char>(b[i + c]))) > 2;
        over += differs;
    }
    return over;
}

class RegionCommands : public Cli {
protected:
    // Plans `tasks` regions of `scene` with the scene flags `flags`, renders each with them
    // and `renderFlags` as part_<i><extension>, and returns the part names.
    std::vector<std::string> renderParts(const std::string& scene, int tasks,
                                         const std::vector<std::string>& flags,
                                         const std::string& extension,
                                         const std::vector<std::string>& renderFlags = {"--backend",
                                                                                        "cpu"}) {
        std::vector<std::string> plan = {"plan", scene, "--tasks", std::to_string(tasks)};
        plan.insert(plan.end(), flags.begin(), flags.end());
        const Result planned = run(plan);
        EXPECT_EQ(planned.status, 0) << planned.err;
        std::vector<std::string> parts;
        for (const std::string& line : lines(planned.out)) {
            std::vector<std::string> args = {"render", scene, "-q", "-o",
                                             "part_" + std::to_string(parts.size()) + extension};
            args.insert(args.end(), flags.begin(), flags.end());
            args.insert(args.end(), renderFlags.begin(), renderFlags.end());
            for (const std::string& word : words(line)) args.push_back(word);
            const Result rendered = run(args);
            EXPECT_EQ(rendered.status, 0) << line << ": " << rendered.err;
            parts.push_back("part_" + std::to_string(parts.size()) + extension);
        }
        EXPECT_EQ(parts.size(), static_cast<std::size_t>(tasks));
        return parts;
    }

    // `umbra render scene -o output` with `flags`, then `--backend cpu`.
    void renderFull(const std::string& scene, const std::string& output,
                    const std::vector<std::string>& flags, const std::string& backend = "cpu") {
        std::vector<std::string> args = {"render", scene, "-q", "-o", output, "--backend", backend};
        args.insert(args.end(), flags.begin(), flags.end());
        const Result result = run(args);
        ASSERT_EQ(result.status, 0) << result.err;
    }

    Result assemble(const std::string& output, const std::vector<std::string>& parts) {
        std::vector<std::string> args = {"assemble", output};
        args.insert(args.end(), parts.begin(), parts.end());
        return run(args);
    }

    std::string file(const std::string& name) const { return readFile(folder_ / name); }
};

TEST_F(RegionCommands, CpuPartsAssembleToTheFullRenderByteForByte) {
    const std::vector<std::string> flags = {"--width", "37", "--height", "23", "--samples", "4"};
    const std::string scene = scenePath("whitted.json");
    const std::vector<std::string> parts = renderParts(scene, 5, flags, ".png");
    const Result assembled = assemble("whole.png", parts);
    ASSERT_EQ(assembled.status, 0) << assembled.err;
    EXPECT_NE(assembled.out.find("wrote whole.png (37x23 from 5 parts)"), std::string::npos);
    renderFull(scene, "full.png", flags);
    EXPECT_EQ(file("whole.png"), file("full.png"));

    // The sidecar names its render and region.
    const nlohmann::json sidecar = nlohmann::json::parse(file("part_0.png.json"));
    EXPECT_EQ(sidecar["umbra"], "region");
    EXPECT_EQ(sidecar["width"], 37);
    EXPECT_EQ(sidecar["height"], 23);
    EXPECT_EQ(sidecar["region"][0], 0);
    EXPECT_EQ(sidecar["backend"], "cpu");
}

// Every pixel its own task: 1-pixel regions, in PPM.
TEST_F(RegionCommands, OnePixelPartsAssemble) {
    const std::vector<std::string> flags = {"--width", "3", "--height", "2"};
    const std::string scene = scenePath("default.json");
    const std::vector<std::string> parts = renderParts(scene, 6, flags, ".ppm");
    for (const std::string& part : parts) {
        const nlohmann::json sidecar = nlohmann::json::parse(file(part + ".json"));
        EXPECT_EQ(sidecar["region"][2], 1);
        EXPECT_EQ(sidecar["region"][3], 1);
    }
    ASSERT_EQ(assemble("whole.ppm", parts).status, 0);
    renderFull(scene, "full.ppm", flags);
    EXPECT_EQ(file("whole.ppm"), file("full.ppm"));
}

// PFM parts keep the floats: assembled into PNG they give the full render's PNG, depth
// included, which 8-bit images scale by the whole image's largest t.
TEST_F(RegionCommands, PfmPartsOfEveryOutputAssembleIntoAnyFormat) {
    const std::string scene = scenePath("whitted.json");
    for (const std::string aov : {"depth", "normal", "primitive", "shadow"}) {
        SCOPED_TRACE(aov);
        const std::vector<std::string> flags = {"--width", "31",        "--height",
                                                "17",      "--samples", "4"};
        const std::vector<std::string> parts =
            renderParts(scene, 3, flags, ".pfm", {"--backend", "cpu", "--aov", aov});
        ASSERT_EQ(assemble("whole.png", parts).status, 0);
        ASSERT_EQ(assemble("whole.pfm", parts).status, 0);
        std::vector<std::string> full = flags;
        full.insert(full.end(), {"--aov", aov});
        renderFull(scene, "full.png", full);
        renderFull(scene, "full.pfm", full);
        EXPECT_EQ(file("whole.png"), file("full.png"));
        EXPECT_EQ(file("whole.pfm"), file("full.pfm"));
    }
}

// The GPU's parts, against its own full render and the CPU reference's, within §6.
TEST_F(RegionCommands, GpuPartsAgreeWithTheFullRender) {
    const std::vector<std::string> flags = {"--width", "45", "--height", "29", "--samples", "4"};
    const std::string scene = scenePath("whitted.json");
    const std::vector<std::string> parts =
        renderParts(scene, 4, flags, ".pfm", {"--backend", "gpu"});
    const Result assembled = assemble("whole.ppm", parts);
    ASSERT_EQ(assembled.status, 0) << assembled.err;
    for (const std::string backend : {"gpu", "cpu"}) {
        renderFull(scene, "full.ppm", flags, backend);
        const std::string a = ppmPixels(file("whole.ppm"));
        const std::string b = ppmPixels(file("full.ppm"));
        ASSERT_EQ(a.size(), std::size_t{45 * 29 * 3});
        EXPECT_LE(pixelsOverTwo(a, b) * 1000, std::size_t{45 * 29}) << backend;
    }
}

TEST_F(RegionCommands, PlanLinesTileTheImageAndRepeat) {
    const std::vector<std::string> args = {
        "plan", scenePath("whitted.json"), "--tasks", "7", "--width", "64", "--height", "48"};
    const Result first = run(args);
    ASSERT_EQ(first.status, 0) << first.err;
    EXPECT_EQ(run(args).out, first.out);
    std::vector<int> covered(64 * 48, 0);
    for (const std::string& line : lines(first.out)) {
        const std::vector<std::string> w = words(line);
        ASSERT_EQ(w.size(), 2u) << line;
        ASSERT_EQ(w[0], "--region");
        int x, y, width, height;
        ASSERT_EQ(std::sscanf(w[1].c_str(), "%d,%d,%d,%d", &x, &y, &width, &height), 4) << line;
        for (int j = y; j < y + height; ++j)
            for (int i = x; i < x + width; ++i) ++covered.at(j * 64 + i);
    }
    EXPECT_EQ(lines(first.out).size(), 7u);
    EXPECT_TRUE(std::all_of(covered.begin(), covered.end(), [](int n) { return n == 1; }));

    const Result verbose = run({"plan", scenePath("whitted.json"), "--tasks", "2", "-v"});
    EXPECT_NE(verbose.err.find("of the expected cost"), std::string::npos) << verbose.err;
    expectOneLineError(
        run({"plan", scenePath("whitted.json"), "--tasks", "7", "--width", "2", "--height", "3"}),
        2, "more tasks than the 2x3 image has pixels");
}

TEST_F(RegionCommands, PlanOfAnAnimationGivesOneTimePerFrame) {
    const std::string truck = scenePath("models/gltf/CesiumMilkTruck/glTF/CesiumMilkTruck.gltf");
    const Result frames = run({"plan", truck, "--frames", "3", "--fps", "2"});
    ASSERT_EQ(frames.status, 0) << frames.err;
    EXPECT_EQ(frames.out, "--time 0\n--time 0.5\n--time 1\n");
    const Result tiled = run({"plan", truck, "--frames", "2", "--tasks", "2", "--time", "1",
                              "--width", "8", "--height", "4"});
    ASSERT_EQ(tiled.status, 0) << tiled.err;
    const std::vector<std::string> planned = lines(tiled.out);
    ASSERT_EQ(planned.size(), 4u);
    EXPECT_EQ(planned[0].rfind("--time 1 --region ", 0), 0u) << planned[0];
    EXPECT_EQ(planned[3].rfind("--time 1.0416666666666667 --region ", 0), 0u) << planned[3];
    expectOneLineError(run({"plan", scenePath("whitted.json"), "--frames", "2"}), 2,
                       "need a .gltf or .glb");
    // --animation picks the animation of the frames, without a --time.
    const std::string fox = scenePath("models/gltf/Fox/glTF/Fox.gltf");
    const Result running = run({"plan", fox, "--frames", "2", "--animation", "2"});
    ASSERT_EQ(running.status, 0) << running.err;
    EXPECT_EQ(running.out, "--time 0\n--time 0.041666666666666664\n");
    expectOneLineError(run({"plan", fox, "--frames", "2", "--animation", "3"}), 2, "animation");
    expectOneLineError(run({"plan", fox, "--animation", "2"}), 2,
                       "--animation needs --time or --frames");
}

// Each refusal is one line and exit 2, and writes nothing.
TEST_F(RegionCommands, AssemblyRefusesPartsThatDoNotTileOneRender) {
    const std::string scene = scenePath("whitted.json");
    const std::vector<std::string> flags = {"--width", "16", "--height", "8"};
    const std::vector<std::string> parts = renderParts(scene, 3, flags, ".png");
    ASSERT_EQ(parts.size(), 3u);
    auto render = [&](const std::vector<std::string>& extra, const std::string& output) {
        std::vector<std::string> args = {"render", scene, "-q", "-o", output, "--backend", "cpu"};
        args.insert(args.end(), extra.begin(), extra.end());
        EXPECT_EQ(run(args).status, 0) << output;
    };
    render({"--width", "16", "--height", "8", "--region", "0,0,4,4"}, "overlap.png");
    render({"--width", "16", "--height", "9", "--region", "0,0,4,4"}, "taller.png");
    render({"--width", "16", "--height", "8", "--exposure", "1", "--region", "0,0,4,4"},
           "brighter.png");
    render({"--width", "16", "--height", "8", "--region", "0,0,4,4"}, "part.ppm");
    render({"--width", "16", "--height", "8"}, "whole.png");
    const std::vector<std::string> before = files();

    expectOneLineError(assemble("out.png", {parts[0], parts[1]}), 2,
                       "uncovered (a part is missing)");
    expectOneLineError(assemble("out.png", {parts[0], parts[1], parts[2], "overlap.png"}), 2,
                       "overlaps");
    expectOneLineError(assemble("out.png", {parts[0], "taller.png"}), 2, "of a 16x9 image");
    expectOneLineError(assemble("out.png", {parts[0], "brighter.png"}), 2,
                       "a part of another render");
    expectOneLineError(assemble("out.png", {parts[0], "part.ppm"}), 2, "a .ppm part");
    expectOneLineError(assemble("out.png", {"whole.png"}), 2, "no region sidecar");
    expectOneLineError(assemble("out.png", {parts[0], parts[1], parts[2], "./" + parts[1]}), 2,
                       "given twice");
    expectOneLineError(assemble("out.pfm", parts), 2, "8-bit parts make a .png or .ppm");
    expectOneLineError(assemble("out.gif", parts), 2, "unknown image format");
    // Sidecars with fields of the wrong type or sizes beyond the image format's.
    const std::string good = file(parts[0] + ".json");
    for (const auto& [from, to, fragment] :
         {std::tuple<std::string, std::string, std::string>{"\"umbra\": \"region\"", "\"umbra\": 1",
                                                            "not a region sidecar"},
          {"\"version\": 1", "\"version\": \"1\"", "\"version\" is not an integer"},
          {"\"width\": 16", "\"width\": 1000000", "not in 1..16384"},
          {"\"width\": 16", "\"width\": 4294967312", "not in 1..16384"},
          {"\"width\": 16", "\"width\": 1e300", "\"width\" is not an integer"},
          {"\"output\": \"color\"", "\"output\": \"colour\"", "unknown \"output\""}}) {
        SCOPED_TRACE(to);
        std::string bad = good;
        ASSERT_NE(bad.find(from), std::string::npos);
        bad.replace(bad.find(from), from.size(), to);
        write(parts[0] + ".json", bad);
        expectOneLineError(assemble("out.png", parts), 2, fragment);
    }
    write(parts[0] + ".json", good);
    // An image replaced after its sidecar was written.
    fs::copy_file(folder_ / parts[1], folder_ / parts[0], fs::copy_options::overwrite_existing);
    expectOneLineError(assemble("out.png", parts), 2, "not the image its sidecar");
    std::vector<std::string> after = files();
    EXPECT_EQ(after, before);  // no out.* left behind
}

TEST_F(RegionCommands, RenderRefusesABadRegion) {
    const std::string scene = scenePath("whitted.json");
    const std::vector<std::string> size = {"--width", "16", "--height", "8"};
    auto refused = [&](const std::vector<std::string>& extra, const std::string& fragment) {
        std::vector<std::string> args = {"render", scene, "-o", "part.png"};
        args.insert(args.end(), size.begin(), size.end());
        args.insert(args.end(), extra.begin(), extra.end());
        expectOneLineError(run(args), 2, fragment);
        EXPECT_TRUE(files().empty());
    };
    refused({"--region", "0,0,17,8"}, "not a rectangle inside the 16x8 image");
    refused({"--region", "16,0,1,1"}, "not a rectangle inside the 16x8 image");
    refused({"--region", "0,0,0,1"}, "W and H > 0");
    refused({"--region", "1,2,3"}, "expected X,Y,W,H");
    refused({"--region", "1,2,3,4,5"}, "expected X,Y,W,H");
    refused({"--region", "a,b,c,d"}, "expected X,Y,W,H");
    refused({"--region", "0,0,4,4", "--aov", "depth"}, "needs a .pfm output");
    expectOneLineError(run({"render", scene, "-o", "big.png", "--width", "16384", "--height",
                            "8192", "--region", "0,0,16384,4097"}),
                       2, "a PNG part holds at most 2^26 pixels");
}

}  // namespace
}  // namespace cli_test
