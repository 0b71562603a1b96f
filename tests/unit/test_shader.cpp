// The shader side of the Vulkan backend: run-time compilation, --shader-dir and --define,
// the workgroup size, and the one GPU data layout that host and shader share.
#include <unistd.h>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "base/embedded.h"
#include "base/errors.h"
#include "support/both_backends.h"
#include "vulkan/shader_compiler.h"

namespace umbra {
namespace {

namespace fs = std::filesystem;

// A copy of the built-in shaders in a folder of the test's own, to edit.
class ShaderFolder : public ::testing::Test {
protected:
    void SetUp() override {
        folder_ = fs::temp_directory_path() /
                  ("umbra-shaders-" +
                   std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                   "-" + std::to_string(::getpid()));
        fs::remove_all(folder_);
        fs::create_directories(folder_);
        for (const embedded::File& file : embedded::shaderFiles()) {
            std::ofstream(folder_ / std::string(file.name), std::ios::binary) << file.text;
        }
    }
    void TearDown() override { fs::remove_all(folder_); }

    // Replaces the first `from` in `name` by `to`.
    void edit(const std::string& name, const std::string& from, const std::string& to) {
        std::string text = *ShaderSources(folder_).read(name);
        const std::size_t at = text.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        text.replace(at, from.size(), to);
        std::ofstream(folder_ / name, std::ios::binary) << text;
    }

    fs::path folder_;
};

GpuOptions validatedOptions() {
    GpuOptions options;
    options.validation = true;
    return options;
}

TEST(ShaderCompiler, BuiltInShaderCompilesToSpirv) {
    const std::vector<std::uint32_t> spirv =
        compileComputeShader(ShaderSources(), "raytrace.comp", {});
    ASSERT_GT(spirv.size(), 5u);
    EXPECT_EQ(spirv[0], 0x07230203u);  // the SPIR-V magic number
}

// The opcodes of `spirv`'s instructions, with OpDecorate's decoration as opcode * 1000 + it.
std::vector<std::uint32_t> opcodesOf(const std::vector<std::uint32_t>& spirv) {
    constexpr std::uint32_t kOpDecorate = 71;
    std::vector<std::uint32_t> opcodes;
    for (std::size_t i = 5; i < spirv.size();) {
        const std::uint32_t words = spirv[i] >> 16;
        const std::uint32_t opcode = spirv[i] & 0xffffu;
        opcodes.push_back(opcode == kOpDecorate ? opcode * 1000 + spirv[i + 2] : opcode);
        i += words == 0 ? 1 : words;
    }
    return opcodes;
}

// What a CPU device gets (specializeSpirv): the constants frozen and the code they leave dead
// gone, for a scene of spheres under a directional light and for one with every feature.
TEST(ShaderCompiler, SpecializedSpirvHasNoSpecializationConstantsAndLessCode) {
    constexpr std::uint32_t kOpSpecConstantTrue = 48, kOpSpecConstantOp = 52;
    constexpr std::uint32_t kSpecIdDecoration = 71 * 1000 + 1;
    const auto specializable = [&](const std::vector<std::uint32_t>& spirv) {
        int count = 0;
        for (std::uint32_t opcode : opcodesOf(spirv)) {
            count += (opcode >= kOpSpecConstantTrue && opcode <= kOpSpecConstantOp) ||
                     opcode == kSpecIdDecoration;
        }
        return count;
    };
    const std::vector<std::uint32_t> spirv =
        compileComputeShader(ShaderSources(), "raytrace.comp", {});
    EXPECT_GT(specializable(spirv), 5);
    const std::uint32_t spheres = gpu::kSceneSpheres | gpu::kSceneDirectionalLights;
    const std::vector<std::uint32_t> small =
        specializeSpirv(spirv, {{0, 8}, {1, 8}, {2, 0}, {3, 0}, {4, spheres}});
    const std::vector<std::uint32_t> everything = specializeSpirv(
        spirv, {{0, 8}, {1, 8}, {2, gpu::kSurfaceTestsAll}, {3, 1}, {4, gpu::kSceneFeaturesAll}});
    EXPECT_EQ(specializable(small), 0);
    EXPECT_EQ(specializable(everything), 0);
    EXPECT_EQ(small[0], 0x07230203u);
    EXPECT_LT(small.size(), spirv.size() * 2 / 3);
    EXPECT_LT(small.size(), everything.size());
}

// The built-in shaders are the shaders/ folder as it is: every file of it (its .comp, .glsl
// and .h), no other, with the same text.
TEST(ShaderCompiler, EveryShaderFileIsBuiltIn) {
    std::map<std::string, std::string> folder;
    for (const fs::directory_entry& entry :
         fs::directory_iterator(fs::path(UMBRA_SOURCE_DIR) / "shaders")) {
        const std::string extension = entry.path().extension().string();
        if (!entry.is_regular_file() ||
            (extension != ".comp" && extension != ".glsl" && extension != ".h")) {
            continue;
        }
        std::ifstream in(entry.path(), std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        folder[entry.path().filename().string()] = text.str();
    }
    std::map<std::string, std::string> builtIn;
    for (const embedded::File& file : embedded::shaderFiles()) {
        EXPECT_TRUE(builtIn.emplace(std::string(file.name), std::string(file.text)).second)
            << file.name << " is built in twice";
    }
    for (const auto& [name, text] : folder) {
        const auto file = builtIn.find(name);
        if (file == builtIn.end()) {
            ADD_FAILURE() << "shaders/" << name << " is not built in";
            continue;
        }
        EXPECT_EQ(file->second, text) << "the built-in " << name << " differs from shaders/";
        EXPECT_EQ(ShaderSources().read(name), text) << name;
    }
    for (const auto& [name, text] : builtIn) {
        EXPECT_TRUE(folder.count(name)) << "the built-in " << name << " is not in shaders/";
    }
    EXPECT_TRUE(folder.count("raytrace.comp"));
    EXPECT_TRUE(folder.count("layout.h"));
    EXPECT_FALSE(ShaderSources().read("../CMakeLists.txt").has_value());
}

TEST(ShaderCompiler, DefinesReachThePreprocessor) {
    const std::vector<ShaderDefine> defines = {ShaderDefine::parse("UMBRA_SOMETHING"),
                                               ShaderDefine::parse("UMBRA_VALUE=3")};
    EXPECT_EQ(defines[0].value, "1");
    EXPECT_EQ(defines[1].value, "3");
    EXPECT_FALSE(compileComputeShader(ShaderSources(), "raytrace.comp", defines).empty());
}

TEST(ShaderCompiler, MalformedDefineIsAnInputError) {
    EXPECT_THROW(ShaderDefine::parse("=3"), InputError);
    EXPECT_THROW(ShaderDefine::parse("1ABC"), InputError);
    EXPECT_THROW(ShaderDefine::parse("A-B=1"), InputError);
}

TEST_F(ShaderFolder, BrokenShaderNamesTheFileAndLine) {
    edit("shade.glsl", "float attenuation(", "float attenuation(nonsense");
    try {
        compileComputeShader(ShaderSources(folder_), "raytrace.comp", {});
        FAIL() << "a broken shader compiled";
    } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        EXPECT_NE(message.find("shade.glsl:"), std::string::npos) << message;
        EXPECT_NE(message.find("does not compile"), std::string::npos) << message;
    }
}

TEST_F(ShaderFolder, MissingIncludeIsAnInputError) {
    fs::remove(folder_ / "camera.glsl");
    EXPECT_THROW(compileComputeShader(ShaderSources(folder_), "raytrace.comp", {}), InputError);
}

TEST_F(ShaderFolder, ShaderDirAndDefineChangeTheImage) {
    // A variant that paints misses magenta when UMBRA_TEST_MAGENTA is defined.
    edit("raytrace.comp", "return tree.weight * vec3(scene.background);",
         "#ifdef UMBRA_TEST_MAGENTA\n"
         "        return vec3(1.0, 0.0, 1.0);\n"
         "#endif\n"
         "        return tree.weight * vec3(scene.background);");
    Scene scene = test::onePixelScene();
    scene.background = {0.0f, 0.5f, 0.0f};
    const PackedScene packed = pack(scene);

    GpuOptions options = validatedOptions();
    options.shaderDir = folder_;
    EXPECT_EQ(VulkanRenderer(options).render(packed, {}).at(0, 0), vec3(0.0f, 0.5f, 0.0f));
    options.defines = {ShaderDefine::parse("UMBRA_TEST_MAGENTA")};
    EXPECT_EQ(VulkanRenderer(options).render(packed, {}).at(0, 0), vec3(1.0f, 0.0f, 1.0f));
}

TEST(Workgroup, EverySizeGivesTheSameImage) {
    Scene scene = defaultScene();
    scene.camera.width = 45;
    scene.camera.height = 29;
    scene.samples = 1;
    const PackedScene packed = pack(scene);
    const Image expected = test::sharedRenderer().render(packed, {});
    // 4x2 blocks of lanes (raytrace.comp lanePixel), 1 to 8 of them to a row, or rows where the
    // size cannot be cut into blocks (7x3, 8x3, 1x1).
    for (const auto& [width, height] :
         {std::pair{1, 1}, {16, 4}, {7, 3}, {32, 32}, {4, 2}, {12, 6}, {8, 3}}) {
        GpuOptions options = validatedOptions();
        options.workgroupWidth = width;
        options.workgroupHeight = height;
        const Image image = VulkanRenderer(options).render(packed, {});
        EXPECT_EQ(image.pixels, expected.pixels) << width << "x" << height;
    }
}

TEST(Workgroup, LargerThanTheDeviceAllowsIsAnInputError) {
    GpuOptions options = validatedOptions();
    options.workgroupWidth = 4096;
    options.workgroupHeight = 4096;
    EXPECT_THROW(VulkanRenderer{options}, InputError);
}

// DESIGN.md: layout.h is the one definition; glslang must lay out every member of the
// shader's blocks where the C++ static_asserts put it, or the shader would read the wrong
// numbers. (The scene's arrays are texel buffers that raytrace.comp reads slot by slot in
// layout.h's member order; layout.h pins each struct's size to its k...Words slots.)
TEST(Layout, ShaderAndHostAgreeOnEveryOffsetAndSize) {
    const auto members = reflectShaderMembers(ShaderSources(), "raytrace.comp", {});
    const auto expect = [&](const std::string& name, std::size_t offset, std::size_t stride) {
        const auto member = members.find(name);
        ASSERT_NE(member, members.end()) << name << " is not in the shader's reflection";
        EXPECT_EQ(static_cast<std::size_t>(member->second.offset), offset) << name;
        EXPECT_EQ(static_cast<std::size_t>(member->second.stride), stride) << name;
    };
#define UMBRA_EXPECT_MEMBER(block, Type, member) \
    expect(block "." #member, offsetof(gpu::Type, member), 0)
    UMBRA_EXPECT_MEMBER("scene", SceneUniforms, cameraPosition);
    UMBRA_EXPECT_MEMBER("scene", SceneUniforms, cameraRight);
    UMBRA_EXPECT_MEMBER("scene", SceneUniforms, cameraUp);
    UMBRA_EXPECT_MEMBER("scene", SceneUniforms, cameraForward);
    UMBRA_EXPECT_MEMBER("scene", SceneUniforms, background);
    UMBRA_EXPECT_MEMBER("scene", SceneUniforms, ambient);
    UMBRA_EXPECT_MEMBER("scene", SceneUniforms, image);
    UMBRA_EXPECT_MEMBER("scene", SceneUniforms, counts);
    UMBRA_EXPECT_MEMBER("scene", SceneUniforms, options);
    UMBRA_EXPECT_MEMBER("scene", SceneUniforms, bvh);
    UMBRA_EXPECT_MEMBER("scene", SceneUniforms, exposure);
    UMBRA_EXPECT_MEMBER("scene", SceneUniforms, tracing);
    UMBRA_EXPECT_MEMBER("tile", TileConstants, origin);
    UMBRA_EXPECT_MEMBER("tile", TileConstants, band);
    UMBRA_EXPECT_MEMBER("counter", RayCounter, rays);
#undef UMBRA_EXPECT_MEMBER
    expect("pixels", 0, sizeof(glm::vec4));
}

}  // namespace
}  // namespace umbra
