// DESIGN.md "The two implementations of the contract": host/reference/X.cpp mirrors
// shaders/X.glsl function for function, same names, same order. This test reads each pair
// and checks it.
#include <algorithm>
#include <cctype>
#include <cstddef>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace umbra {
namespace {

std::string readSource(const std::string& path) {
    std::ifstream in(std::string(UMBRA_SOURCE_DIR) + "/" + path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// The text with its comments, string and character literals and preprocessor lines blanked,
// so that nothing in them reads as code (line breaks are kept).
std::string codeOnly(const std::string& text) {
    std::string code;
    std::size_t i = 0;
    bool lineStart = true;
    while (i < text.size()) {
        const char c = text[i];
        const char next = i + 1 < text.size() ? text[i + 1] : '\0';
        if (c == '/' && next == '/') {
            while (i < text.size() && text[i] != '\n') ++i;
        } else if (c == '/' && next == '*') {
            const std::size_t end = text.find("*/", i + 2);
            i = end == std::string::npos ? text.size() : end + 2;
            code += ' ';
        } else if (c == '"' || c == '\'') {
            for (++i; i < text.size() && text[i] != c; ++i) {
                if (text[i] == '\\') ++i;
            }
            ++i;
            code += ' ';
        } else if (c == '#' && lineStart) {
            // A directive runs to the end of the line, or further after a backslash.
            while (i < text.size() && !(text[i] == '\n' && text[i - 1] != '\\')) ++i;
        } else {
            if (c == '\n')
                lineStart = true;
            else if (!std::isspace(static_cast<unsigned char>(c)))
                lineStart = false;
            code += c;
            ++i;
        }
    }
    return code;
}

bool isIdentifierChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

// Identifiers and numbers as one token each, "::" and "->" as one, any other character alone.
std::vector<std::string> tokens(const std::string& code) {
    std::vector<std::string> result;
    for (std::size_t i = 0; i < code.size();) {
        if (std::isspace(static_cast<unsigned char>(code[i]))) {
            ++i;
        } else if (isIdentifierChar(code[i])) {
            const std::size_t start = i;
            while (i < code.size() && isIdentifierChar(code[i])) ++i;
            result.push_back(code.substr(start, i - start));
        } else if (code.compare(i, 2, "::") == 0 || code.compare(i, 2, "->") == 0) {
            result.push_back(code.substr(i, 2));
            i += 2;
        } else {
            result.push_back(std::string(1, code[i]));
            ++i;
        }
    }
    return result;
}

bool isIdentifier(const std::string& token) {
    return !token.empty() && !std::isdigit(static_cast<unsigned char>(token[0])) &&
           isIdentifierChar(token[0]);
}

// If `statement` (the tokens before a "{") opens a function definition, its name
// ("Class::member" for a qualified one); else "". A definition is `type name(params)`,
// optionally followed by qualifiers, a trailing return type or a constructor's initializers.
std::string definedFunction(const std::vector<std::string>& statement) {
    static const std::set<std::string> kQualifiers = {"const", "noexcept", "override",
                                                      "final", "&",        "&&"};
    // Skip attributes ([[...]]) and template heads (template <...>), which may hold parens.
    std::size_t i = 0;
    int angleDepth = 0;
    int bracketDepth = 0;
    for (; i < statement.size(); ++i) {
        const std::string& token = statement[i];
        if (token == "[")
            ++bracketDepth;
        else if (token == "]")
            --bracketDepth;
        else if (token == "<" && i > 0 && (statement[i - 1] == "template" || angleDepth > 0))
            ++angleDepth;
        else if (token == ">" && angleDepth > 0)
            --angleDepth;
        else if (token == "(" && bracketDepth == 0 && angleDepth == 0)
            break;
        else if (token == "=" && bracketDepth == 0 && angleDepth == 0)
            return "";  // a variable
    }
    if (i == 0 || i == statement.size() || !isIdentifier(statement[i - 1])) return "";
    std::string name = statement[i - 1];
    for (std::size_t j = i - 1;
         j >= 2 && statement[j - 1] == "::" && isIdentifier(statement[j - 2]); j -= 2) {
        name = statement[j - 2] + "::" + name;
    }
    // The parameters' closing paren, then only what may come between it and the body.
    int parenDepth = 0;
    std::size_t close = i;
    for (; close < statement.size(); ++close) {
        if (statement[close] == "(") ++parenDepth;
        if (statement[close] == ")" && --parenDepth == 0) break;
    }
    if (close == statement.size()) return "";
    for (std::size_t j = close + 1; j < statement.size(); ++j) {
        const std::string& token = statement[j];
        if (token == ":" || token == "->") return name;
        if (kQualifiers.count(token) == 0) return "";  // e.g. GLSL's layout(...) uniform Block
    }
    return name;
}

// The functions defined at the top level of a C++ or GLSL source, in order: in no braces
// but those of namespaces.
std::vector<std::string> definedFunctions(const std::string& text) {
    std::vector<std::string> functions;
    std::vector<bool> namespaceBraces;  // the open braces, true for a namespace's
    std::vector<std::string> statement;
    const auto atTopLevel = [&] {
        for (bool isNamespace : namespaceBraces)
            if (!isNamespace) return false;
        return true;
    };
    for (const std::string& token : tokens(codeOnly(text))) {
        if (!atTopLevel()) {
            if (token == "{") namespaceBraces.push_back(false);
            if (token == "}") namespaceBraces.pop_back();
            continue;
        }
        if (token == "{") {
            const bool isNamespace = !statement.empty() && statement[0] == "namespace";
            if (!isNamespace) {
                const std::string name = definedFunction(statement);
                if (!name.empty()) functions.push_back(name);
            }
            namespaceBraces.push_back(isNamespace);
            statement.clear();
        } else if (token == "}") {
            if (!namespaceBraces.empty()) namespaceBraces.pop_back();
            statement.clear();
        } else if (token == ";") {
            statement.clear();
        } else {
            statement.push_back(token);
        }
    }
    return functions;
}

std::string joined(const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
    return "[" + text + "]";
}

// `functions` without `exceptions`; fails the test for an exception that is not there, so
// that the list cannot outlive what it excuses.
std::vector<std::string> without(const std::vector<std::string>& functions,
                                 const std::vector<std::string>& exceptions,
                                 const std::string& file) {
    const std::set<std::string> excepted(exceptions.begin(), exceptions.end());
    for (const std::string& exception : exceptions) {
        EXPECT_TRUE(std::find(functions.begin(), functions.end(), exception) != functions.end())
            << file << " defines no " << exception << ", listed as defined there on purpose";
    }
    std::vector<std::string> kept;
    for (const std::string& function : functions)
        if (excepted.count(function) == 0) kept.push_back(function);
    return kept;
}

struct MirrorPair {
    std::string shader;                   // under shaders/
    std::string reference;                // under host/reference/
    std::vector<std::string> shaderOnly;  // defined in the shader alone, on purpose
    std::vector<std::string> referenceOnly;
};

std::vector<MirrorPair> mirrorPairs() {
    return {
        {"camera.glsl", "camera.cpp", {}, {}},
        {"intersect.glsl", "intersect.cpp", {}, {}},
        {"bvh.glsl", "bvh.cpp", {}, {}},
        {"shade.glsl", "shade.cpp", {}, {}},
        {"texture.glsl", "texture.cpp", {}, {}},
        {"material.glsl", "material.cpp", {}, {}},
        {"raytrace.comp",
         "raytrace.cpp",
         // The scene's arrays are texel buffers on the GPU (layout.h): these read a struct
         // back from its words. The reference reads PackedScene's vectors directly.
         {"floatSlot", "intSlot", "sphereAt", "planeAt", "triangleAt", "triangleAttributesAt",
          "triangleTangentsAt",
          "materialAt", "textureAt", "lightAt", "bvhNodeAt", "bvhPrimitiveAt", "texelAt",
          // The dispatch: one invocation per pixel (lanePixel: which), its rays summed per
          // subgroup into the 64-bit counter. The reference's is
          // ReferenceRenderer::renderImage, below.
          "lanePixel", "countRays", "main",
          // The specialization on what the scene holds (layout.h kScene*): the reference
          // branches for real.
          "sceneHas"},
         // The Backend around renderPixel (raytrace.h): threads over the rows, the progress
         // and the clock, which the Vulkan renderer does on the host.
         {"ReferenceRenderer::ReferenceRenderer", "ReferenceRenderer::device",
          "ReferenceRenderer::renderImage"}},
    };
}

TEST(Mirror, EachReferenceFileDefinesTheShadersFunctionsInTheSameOrder) {
    for (const MirrorPair& pair : mirrorPairs()) {
        const std::string shaderPath = "shaders/" + pair.shader;
        const std::string referencePath = "host/reference/" + pair.reference;
        const std::string shaderText = readSource(shaderPath);
        const std::string referenceText = readSource(referencePath);
        ASSERT_FALSE(shaderText.empty()) << shaderPath;
        ASSERT_FALSE(referenceText.empty()) << referencePath;
        const std::vector<std::string> shader =
            without(definedFunctions(shaderText), pair.shaderOnly, shaderPath);
        const std::vector<std::string> reference =
            without(definedFunctions(referenceText), pair.referenceOnly, referencePath);
        EXPECT_FALSE(shader.empty()) << shaderPath;
        EXPECT_EQ(shader, reference) << shaderPath << " defines " << joined(shader) << "\n"
                                     << referencePath << " defines " << joined(reference);
    }
}

// The parser itself, on what the sources use.
TEST(Mirror, FindsTopLevelDefinitionsOnly) {
    const std::string source = R"(
#include "x.h"
#define kMacro(a) { a }
namespace umbra::reference {
namespace {
// int commented(int a) {
constexpr float kValue = 1.0f;
struct Inner { int member(int a) { return a; } };
[[gnu::always_inline]] inline float first(vec3 a, float b) { if (b) { return 1.0f; } return 0.0f; }
}  // namespace
const char* text = "int quoted() {";
template <typename T> T second(T a) { return a; }
bool declared(int a);
precise vec3 third(Ray ray, out int count) { return vec3(0.0); }
auto lambda = [](int a) { return a; };
std::string Renderer::device() const { return ""; }
Renderer::Renderer(unsigned threads) : threads_(threads) {}
}  // namespace umbra::reference
layout(std140, set = 0, binding = 0) uniform SceneBlock { SceneUniforms scene; };
void main() {}
)";
    EXPECT_EQ(definedFunctions(source),
              (std::vector<std::string>{"first", "second", "third", "Renderer::device",
                                        "Renderer::Renderer", "main"}));
}

}  // namespace
}  // namespace umbra
