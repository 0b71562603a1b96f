#include "vulkan/shader_compiler.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <unordered_map>

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>
#include <glslang/build_info.h>
#include <spirv-tools/libspirv.h>
#include <spirv-tools/optimizer.hpp>

#include "base/embedded.h"
#include "base/errors.h"

namespace umbra {

ShaderSources::ShaderSources(std::filesystem::path folder) : folder_(std::move(folder)) {
    if (!std::filesystem::is_directory(*folder_)) {
        throw InputError("--shader-dir " + folder_->string() + ": not a folder");
    }
}

std::optional<std::string> ShaderSources::read(const std::string& name) const {
    // Includes name files beside the shader, never a path elsewhere.
    if (name.empty() || name.find('/') != std::string::npos || name.find('\\') != std::string::npos) {
        return std::nullopt;
    }
    if (snapshot_) {
        const auto found = snapshot_->find(name);
        if (found == snapshot_->end()) return std::nullopt;
        return found->second;
    }
    if (!folder_) {
        for (const embedded::File& file : embedded::shaderFiles()) {
            if (file.name == name) return std::string(file.text);
        }
        return std::nullopt;
    }
    const std::filesystem::path path = *folder_ / name;
    if (!std::filesystem::is_regular_file(path)) return std::nullopt;
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) return std::nullopt;
    return text.str();
}

std::string ShaderSources::describe(const std::string& name) const {
    return folder_ ? (*folder_ / name).string() : name + " (built in)";
}

std::map<std::string, std::string> ShaderSources::files() const {
    if (snapshot_) return *snapshot_;
    std::map<std::string, std::string> files;
    if (!folder_) {
        for (const embedded::File& file : embedded::shaderFiles()) {
            files.emplace(std::string(file.name), std::string(file.text));
        }
        return files;
    }
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(*folder_, error)) {
        const std::string name = entry.path().filename().string();
        if (!entry.is_regular_file(error)) continue;
        if (std::optional<std::string> text = read(name)) files.emplace(name, std::move(*text));
    }
    return files;
}

ShaderSources ShaderSources::snapshot() const {
    ShaderSources copy = *this;
    copy.snapshot_ = files();
    return copy;
}

ShaderDefine ShaderDefine::parse(const std::string& text) {
    const std::size_t equals = text.find('=');
    ShaderDefine define{text.substr(0, equals), equals == std::string::npos ? "1" : text.substr(equals + 1)};
    const bool identifier =
        !define.name.empty() && !std::isdigit(static_cast<unsigned char>(define.name[0])) &&
        std::all_of(define.name.begin(), define.name.end(),
                    [](unsigned char c) { return std::isalnum(c) || c == '_'; });
    if (!identifier) {
        throw InputError("--define " + text + ": the name must be a C identifier (NAME or NAME=VALUE)");
    }
    if (define.value.find('\n') != std::string::npos) {
        throw InputError("--define " + define.name + ": the value must be one line");
    }
    return define;
}

namespace {

// The target of every compile: GLSL 450 for Vulkan 1.1, SPIR-V 1.3 (compilerIdentity names
// them, so that changing one here also changes the SPIR-V cache's key).
constexpr int kGlslVersion = 450;
constexpr int kVulkanInputVersion = 100;
constexpr auto kVulkanTarget = glslang::EShTargetVulkan_1_1;
constexpr auto kSpirvTarget = glslang::EShTargetSpv_1_3;
constexpr auto kMessages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);

// #include "x" resolved from the same ShaderSources as the entry file.
class Includer : public glslang::TShader::Includer {
public:
    explicit Includer(const ShaderSources& sources) : sources_(sources) {}

    IncludeResult* includeLocal(const char* headerName, const char*, size_t) override {
        std::optional<std::string> text = sources_.read(headerName);
        if (!text) return nullptr;  // glslang reports the missing include with its line
        auto* kept = new std::string(std::move(*text));
        return new IncludeResult(headerName, kept->data(), kept->size(), kept);
    }
    IncludeResult* includeSystem(const char* headerName, const char* includerName,
                                 size_t depth) override {
        return includeLocal(headerName, includerName, depth);
    }
    void releaseInclude(IncludeResult* result) override {
        if (result == nullptr) return;
        delete static_cast<std::string*>(result->userData);
        delete result;
    }

private:
    const ShaderSources& sources_;
};

// glslang's log holds lines like "ERROR: raytrace.comp:12: 'x' : undeclared identifier";
// the first such line says what is wrong, and where.
std::string firstError(const std::string& log) {
    std::istringstream lines(log);
    std::string line;
    while (std::getline(lines, line)) {
        if (line.rfind("ERROR: ", 0) == 0) return line.substr(7);
    }
    std::string flat = log;
    std::replace(flat.begin(), flat.end(), '\n', ' ');
    return flat;
}

void initializeGlslangOnce() {
    static std::once_flag once;
    std::call_once(once, [] {
        glslang::InitializeProcess();
        std::atexit([] { glslang::FinalizeProcess(); });
    });
}

// A parsed and linked program; TProgram keeps pointers to the shader, so both live here.
struct LinkedProgram {
    glslang::TShader shader{EShLangCompute};
    glslang::TProgram program;
};

std::unique_ptr<LinkedProgram> linkComputeShader(const ShaderSources& sources,
                                                 const std::string& entry,
                                                 const std::vector<ShaderDefine>& defines) {
    initializeGlslangOnce();
    const std::optional<std::string> text = sources.read(entry);
    if (!text) throw InputError("shader " + sources.describe(entry) + ": cannot read it");

    std::string preamble;
    for (const ShaderDefine& define : defines) {
        preamble += "#define " + define.name + " " + define.value + "\n";
    }

    auto linked = std::make_unique<LinkedProgram>();
    glslang::TShader& shader = linked->shader;
    const char* strings[] = {text->c_str()};
    const int lengths[] = {static_cast<int>(text->size())};
    const char* names[] = {entry.c_str()};
    shader.setStringsWithLengthsAndNames(strings, lengths, names, 1);
    shader.setPreamble(preamble.c_str());
    shader.setEnvInput(glslang::EShSourceGlsl, EShLangCompute, glslang::EShClientVulkan,
                       kVulkanInputVersion);
    shader.setEnvClient(glslang::EShClientVulkan, kVulkanTarget);
    shader.setEnvTarget(glslang::EShTargetSpv, kSpirvTarget);

    const EShMessages messages = kMessages;
    Includer includer(sources);
    if (!shader.parse(GetDefaultResources(), kGlslVersion, false, messages, includer)) {
        throw InputError("shader " + sources.describe(entry) + " does not compile: " +
                         firstError(shader.getInfoLog()));
    }
    linked->program.addShader(&shader);
    if (!linked->program.link(messages)) {
        throw InputError("shader " + sources.describe(entry) + " does not link: " +
                         firstError(linked->program.getInfoLog()));
    }
    return linked;
}

}  // namespace

std::string compilerIdentity() {
    return "glslang " + std::to_string(GLSLANG_VERSION_MAJOR) + "." +
           std::to_string(GLSLANG_VERSION_MINOR) + "." + std::to_string(GLSLANG_VERSION_PATCH) +
           GLSLANG_VERSION_FLAVOR + ", GLSL " + std::to_string(kGlslVersion) + ", Vulkan input " +
           std::to_string(kVulkanInputVersion) + ", target Vulkan " +
           std::to_string(static_cast<int>(kVulkanTarget)) + ", SPIR-V " +
           std::to_string(static_cast<int>(kSpirvTarget)) + ", messages " +
           std::to_string(static_cast<int>(kMessages)) + ", default resources";
}

std::vector<std::uint32_t> compileComputeShader(const ShaderSources& sources,
                                                const std::string& entry,
                                                const std::vector<ShaderDefine>& defines) {
    const std::unique_ptr<LinkedProgram> linked = linkComputeShader(sources, entry, defines);
    std::vector<std::uint32_t> spirv;
    glslang::GlslangToSpv(*linked->program.getIntermediate(EShLangCompute), spirv);
    return spirv;
}

std::map<std::string, ShaderMember> reflectShaderMembers(const ShaderSources& sources,
                                                         const std::string& entry,
                                                         const std::vector<ShaderDefine>& defines) {
    const std::unique_ptr<LinkedProgram> linked = linkComputeShader(sources, entry, defines);
    glslang::TProgram& program = linked->program;
    program.buildReflection(EShReflectionAllBlockVariables);
    std::map<std::string, ShaderMember> members;
    for (int i = 0; i < program.getNumUniformVariables(); ++i) {
        const glslang::TObjectReflection& variable = program.getUniform(i);
        members[variable.name] = {variable.offset, variable.topLevelArrayStride};
    }
    return members;
}

// The passes of specializeSpirv, in order: what `spirv-opt --freeze-spec-const` and then
// these flags do. Inlining first, so that each function's copy sees the constants its call
// site passes; the dead-code passes run twice, because constant propagation finds more.
namespace {
constexpr const char* kSpecializationPasses =
    "freeze-spec-const fold-spec-const-op-composite merge-return inline-entry-points-exhaustive "
    "eliminate-dead-functions eliminate-local-single-block eliminate-local-single-store "
    "eliminate-dead-branches eliminate-dead-code-aggressive merge-blocks ccp "
    "eliminate-dead-branches eliminate-dead-code-aggressive";
}  // namespace

std::string specializerIdentity() {
    return std::string("SPIRV-Tools ") + spvSoftwareVersionString() + ", Vulkan 1.1, passes " +
           kSpecializationPasses;
}

std::vector<std::uint32_t> specializeSpirv(const std::vector<std::uint32_t>& spirv,
                                           const std::vector<SpecializationValue>& values) {
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> bits;
    for (const SpecializationValue& value : values) bits[value.id] = {value.bits};
    spvtools::Optimizer optimizer(SPV_ENV_VULKAN_1_1);
    std::string firstError;
    optimizer.SetMessageConsumer([&firstError](spv_message_level_t level, const char*,
                                               const spv_position_t&, const char* message) {
        if (level <= SPV_MSG_ERROR && firstError.empty()) firstError = message;
    });
    optimizer.RegisterPass(spvtools::CreateSetSpecConstantDefaultValuePass(bits));
    std::vector<std::string> passes;
    std::istringstream words(kSpecializationPasses);
    for (std::string word; words >> word;) passes.push_back("--" + word);
    if (!optimizer.RegisterPassesFromFlags(passes)) {
        throw DeviceError("SPIRV-Tools does not know a specialization pass: " + firstError);
    }
    std::vector<std::uint32_t> specialized;
    if (!optimizer.Run(spirv.data(), spirv.size(), &specialized)) {
        throw DeviceError("specializing the shader failed: " + firstError);
    }
    return specialized;
}

}  // namespace umbra
