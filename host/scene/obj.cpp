// OBJ and MTL, read line by line from text in memory. Every index is checked against what
// the file has defined so far and every number must parse completely, so any byte sequence
// is either a mesh or one InputError naming the file and line (README "Meshes").
#include "scene/obj.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include "base/errors.h"
#include "scene/image_decode.h"

namespace umbra {
namespace {

constexpr std::string_view kSpaces = " \t\r\v\f";
constexpr auto npos = std::string_view::npos;
// The corners of one face (README "Limits"): far beyond any real polygon, and a bound on what
// one line can cost before its fan of triangles is counted against kMaxModelTriangles.
constexpr std::size_t kMaxFaceCorners = 65536;

// ---- One-line messages --------------------------------------------------------------------

std::string plural(std::size_t count, std::string_view one, std::string_view many) {
    return std::to_string(count) + " " + std::string(count == 1 ? one : many);
}

// ---- Lines and tokens ---------------------------------------------------------------------

std::string_view trim(std::string_view text) {
    const std::size_t first = text.find_first_not_of(kSpaces);
    if (first == std::string_view::npos) return {};
    return text.substr(first, text.find_last_not_of(kSpaces) - first + 1);
}

// The next whitespace-separated token of `rest`, which loses it; empty at the end.
std::string_view nextToken(std::string_view& rest) {
    const std::size_t first = rest.find_first_not_of(kSpaces);
    if (first == std::string_view::npos) {
        rest = {};
        return {};
    }
    rest.remove_prefix(first);
    const std::size_t end = std::min(rest.find_first_of(kSpaces), rest.size());
    const std::string_view token = rest.substr(0, end);
    rest.remove_prefix(end);
    return token;
}

// A statement keyword: letters, digits and '_', not starting with a digit. Anything else
// at the start of a line means the file is not OBJ (or MTL) text.
bool isKeyword(std::string_view word) {
    const auto letter = [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    };
    const auto digit = [](char c) { return c >= '0' && c <= '9'; };
    return !word.empty() && letter(word[0]) &&
           std::all_of(word.begin(), word.end(), [&](char c) { return letter(c) || digit(c); });
}

// The lines of a file, each without its comment ('#' to the end) and line ending (LF or
// CRLF; '\r' counts as a space), and its number for messages.
class LineReader {
public:
    LineReader(std::string_view text, const std::string& fileName)
        : rest(text), fileName(fileName) {
        if (rest.starts_with("\xEF\xBB\xBF")) rest.remove_prefix(3);  // a UTF-8 byte order mark
    }

    // The next line that holds a statement: its keyword and the text after it.
    bool next(std::string_view& keyword, std::string_view& arguments) {
        while (!rest.empty() || !started) {
            started = true;
            const std::size_t end = std::min(rest.find('\n'), rest.size());
            std::string_view line = rest.substr(0, end);
            rest.remove_prefix(std::min(end + 1, rest.size()));
            ++number;
            line = line.substr(0, line.find('#'));
            arguments = line;
            keyword = nextToken(arguments);
            if (keyword.empty()) continue;
            if (!isKeyword(keyword)) fail("not an OBJ/MTL statement: " + quotedText(keyword));
            return true;
        }
        return false;
    }

    std::size_t line() const { return number; }

    [[noreturn]] void fail(const std::string& what) const { failInput(where(), what); }
    std::string where() const { return fileName + ":" + std::to_string(number); }

private:
    std::string_view rest;
    const std::string& fileName;
    std::size_t number = 0;
    bool started = false;
};

// "ignoring "curv" statements": at most one warning per statement kind and file, and at
// most kMaxKinds of them, so that no file can flood stderr.
class IgnoredStatements {
public:
    explicit IgnoredStatements(const Warnings& warn) : warn(warn) {}

    void ignore(std::string_view keyword, const LineReader& lines) {
        constexpr std::size_t kMaxKinds = 10;
        if (kinds.size() > kMaxKinds || !kinds.emplace(keyword).second) return;
        if (kinds.size() > kMaxKinds) {
            warn(lines.where() + ": ignoring this and any further unknown statements");
        } else {
            warn(lines.where() + ": ignoring " + quotedText(keyword) + " statements");
        }
    }

private:
    const Warnings& warn;
    std::set<std::string, std::less<>> kinds;
};

// ---- Numbers ------------------------------------------------------------------------------

float number(std::string_view token, const LineReader& lines) {
    std::string_view digits = token;
    if (digits.starts_with('+')) digits.remove_prefix(1);  // from_chars refuses a '+'
    double value = 0.0;
    const char* end = digits.data() + digits.size();
    const auto [stop, error] = std::from_chars(digits.data(), end, value);
    const bool signTwice = digits.size() < token.size() && digits.starts_with('-');
    if (digits.empty() || signTwice || stop != end || error == std::errc::invalid_argument ||
        std::isnan(value)) {
        lines.fail(quotedText(token) + " is not a number");
    }
    // Out of double's range: too small (1e-400, which is 0 in float) or too large.
    const bool underflow = error == std::errc::result_out_of_range &&
                           (digits.find("e-") != npos || digits.find("E-") != npos);
    if (underflow) return 0.0f;
    if (error == std::errc::result_out_of_range ||
        !(std::fabs(value) <= std::numeric_limits<float>::max())) {
        lines.fail(quotedText(token) + " is out of float range (magnitude above 3.4e38)");
    }
    return static_cast<float>(value);
}

// The numbers that follow a keyword, at most `max` (more is an error).
std::vector<float> numbers(std::string_view arguments, std::size_t max, std::string_view keyword,
                           const LineReader& lines) {
    std::vector<float> values;
    for (std::string_view token = nextToken(arguments); !token.empty();
         token = nextToken(arguments)) {
        if (values.size() == max) {
            lines.fail(std::string(keyword) + " has more than " + plural(max, "number", "numbers"));
        }
        values.push_back(number(token, lines));
    }
    return values;
}

// ---- MTL ----------------------------------------------------------------------------------

bool isTextureStatement(std::string_view keyword) {
    return keyword.starts_with("map_") || keyword == "bump" || keyword == "disp" ||
           keyword == "decal" || keyword == "refl" || keyword == "norm";
}

// map_Kd / map_Ke: [options] file. Of the options only "-clamp on|off" changes umbra's
// picture; the others (offsets, scales, blending, bump multipliers) are skipped with their
// values. The file name is the rest of the line, spaces included.
std::string textureMap(std::string_view arguments, std::string_view keyword,
                       const LineReader& lines, Wrap& wrap, bool& optionsIgnored) {
    static const std::map<std::string_view, std::size_t, std::less<>> kValues = {
        {"-blendu", 1}, {"-blendv", 1},  {"-bm", 1},  {"-boost", 1}, {"-cc", 1},
        {"-clamp", 1},  {"-imfchan", 1}, {"-mm", 2},  {"-o", 3},     {"-s", 3},
        {"-t", 3},      {"-texres", 1},  {"-type", 1}};
    std::string_view rest = trim(arguments);
    while (rest.starts_with('-')) {
        std::string_view peek = rest;
        const std::string_view option = nextToken(peek);
        const auto known = kValues.find(option);
        if (known == kValues.end()) {
            lines.fail(std::string(keyword) + ": unknown option " + quotedText(option));
        }
        std::vector<std::string_view> values;
        for (std::size_t i = 0; i < known->second; ++i) {
            std::string_view next = peek;
            const std::string_view value = nextToken(next);
            if (value.empty()) break;
            // -o, -s, -t take 1 to 3 numbers; the first non-number starts the file name.
            const bool numeric =
                value.find_first_not_of("+-.0123456789eE") == std::string_view::npos;
            if (i > 0 && known->second == 3 && !numeric) break;
            values.push_back(value);
            peek = next;
        }
        if (values.empty())
            lines.fail(std::string(keyword) + ": " + quotedText(option) + " needs a value");
        if (option == "-clamp") {
            if (values[0] != "on" && values[0] != "off") {
                lines.fail(std::string(keyword) + ": -clamp must be on or off");
            }
            wrap = values[0] == "on" ? Wrap::Clamp : Wrap::Repeat;
        } else {
            optionsIgnored = true;
        }
        rest = trim(peek);
    }
    if (rest.empty()) lines.fail(std::string(keyword) + " needs a file name");
    return std::string(rest);
}

// Ka, Kd, Ks, Ke: "r g b", or one number for all three. Never negative.
vec3 colour(std::string_view arguments, std::string_view keyword, const LineReader& lines) {
    std::string_view peek = arguments;
    const std::string_view first = nextToken(peek);
    if (first == "spectral" || first == "xyz") {
        lines.fail(std::string(keyword) + " " + std::string(first) +
                   " colours are not supported (use r g b)");
    }
    const std::vector<float> values = numbers(arguments, 3, keyword, lines);
    if (values.size() != 1 && values.size() != 3) {
        lines.fail(std::string(keyword) + " needs 3 numbers (r g b), not " +
                   std::to_string(values.size()));
    }
    for (const float value : values) {
        if (value < 0.0f) lines.fail(std::string(keyword) + " must not be negative");
    }
    return values.size() == 1 ? vec3(values[0]) : vec3(values[0], values[1], values[2]);
}

// Ns, Ni, d, Tr, illum: exactly one number.
float single(std::string_view arguments, std::string_view keyword, const LineReader& lines) {
    const std::vector<float> values = numbers(arguments, 1, keyword, lines);
    if (values.size() != 1) lines.fail(std::string(keyword) + " needs 1 number");
    return values[0];
}

// d (dissolve) and Tr (transparency, 1 - d): a fraction of coverage.
float fraction(std::string_view arguments, std::string_view keyword, const LineReader& lines) {
    const float value = single(arguments, keyword, lines);
    if (!(value >= 0.0f && value <= 1.0f)) lines.fail(std::string(keyword) + " must be in [0, 1]");
    return value;
}

// shading.md §8: illum 3 and 5 reflect Ks, 4, 6 and 7 also transmit Tf; 5 and 7 weight them
// by Fresnel (f90 stays 1). Other values change nothing. MTL values are taken as given: Ks
// may exceed 1, and Ks + Tf may exceed 1 in a channel (real files have both: the rule
// reflective + transmissive <= 1 is scene-format.md's, for JSON), and nothing is clamped or
// scaled.
void applyIllum(Material& m, int illum, vec3 transmission) {
    const bool reflects = illum >= 3 && illum <= 7;
    const bool transmits = illum == 4 || illum == 6 || illum == 7;
    if (reflects) m.reflective = m.specular;
    if (transmits) m.transmissive = transmission;
    if (illum == 5 || illum == 7) m.fresnel = true;
}

std::string name(std::string_view arguments, std::string_view keyword, const LineReader& lines) {
    const std::string_view text = trim(arguments);
    if (text.empty()) lines.fail(std::string(keyword) + " needs a name");
    return std::string(text);
}

// ---- OBJ ----------------------------------------------------------------------------------

struct Corner {
    std::size_t position = 0;
    std::optional<std::size_t> texcoord;
    std::optional<std::size_t> normal;
};

class ObjReader {
public:
    ObjReader(std::string_view text, const std::string& fileName,
              const std::filesystem::path& baseDir, const Warnings& warn)
        : lines(text, fileName), fileName(fileName), baseDir(baseDir), warn(warn), ignored(warn) {}

    Mesh read() {
        std::string_view keyword;
        std::string_view arguments;
        while (lines.next(keyword, arguments)) statement(keyword, arguments);
        return finish();
    }

private:
    void statement(std::string_view keyword, std::string_view arguments) {
        if (keyword == "v") {
            // x y z, and an optional w (rational curves) or r g b (a common extension),
            // which umbra ignores.
            const std::vector<float> v = numbers(arguments, 6, keyword, lines);
            if (v.size() != 3 && v.size() != 4 && v.size() != 6) {
                lines.fail("v needs 3 numbers (x y z), not " + std::to_string(v.size()));
            }
            positions.emplace_back(v[0], v[1], v[2]);
        } else if (keyword == "vt") {
            const std::vector<float> t = numbers(arguments, 3, keyword, lines);
            if (t.empty()) lines.fail("vt needs 1 to 3 numbers (u v w), not 0");
            // As for glTF: far beyond any texture, and interpolation stays finite.
            for (float value : t) {
                if (std::fabs(value) > 1e30f) lines.fail("a vt value is beyond 1e30");
            }
            // shading.md §3a: OBJ's v = 0 is the bottom row; umbra's is the top.
            texcoords.emplace_back(t[0], 1.0f - (t.size() > 1 ? t[1] : 0.0f));
        } else if (keyword == "vn") {
            const std::vector<float> n = numbers(arguments, 3, keyword, lines);
            if (n.size() != 3) lines.fail("vn needs 3 numbers, not " + std::to_string(n.size()));
            const vec3 normal(n[0], n[1], n[2]);
            // A zero (or unnormalizable) normal is unusable: its faces get the face normal.
            const float lengthSquared = glm::dot(normal, normal);
            const bool usable =
                lengthSquared > 0.0f && lengthSquared <= std::numeric_limits<float>::max();
            normals.push_back(usable ? std::optional(glm::normalize(normal)) : std::nullopt);
        } else if (keyword == "f") {
            face(arguments);
        } else if (keyword == "usemtl") {
            useMaterial(name(arguments, keyword, lines));
        } else if (keyword == "mtllib") {
            materialLibraries(arguments);
        } else if (keyword == "o" || keyword == "g" || keyword == "s") {
            // Object and group names and smoothing groups do not change the triangles.
        } else {
            ignored.ignore(keyword, lines);
        }
    }

    [[noreturn]] void badCorner(std::string_view token) const {
        lines.fail(quotedText(token) + " is not a face vertex (v, v/vt, v//vn or v/vt/vn)");
    }

    // "7", "7/3", "7//2" or "7/3/2", each index 1-based or negative (from the end so far).
    Corner corner(std::string_view token) const {
        std::string_view parts[3];
        std::size_t count = 0;
        for (std::string_view rest = token;;) {
            const std::size_t slash = rest.find('/');
            parts[count++] = rest.substr(0, slash);
            if (slash == std::string_view::npos) break;
            if (count == 3) badCorner(token);
            rest.remove_prefix(slash + 1);
        }
        // v/ and v/vt/ (an empty last part) and /vt are malformed; v//vn has an empty middle.
        if (parts[0].empty() || parts[count - 1].empty()) badCorner(token);
        Corner c;
        c.position = index(parts[0], token, positions.size(), "face", "vertex", "vertices");
        if (count >= 2 && !parts[1].empty()) {
            c.texcoord = index(parts[1], token, texcoords.size(), "texture coordinate",
                               "texture coordinate", "texture coordinates");
        }
        if (count == 3) {
            c.normal = index(parts[2], token, normals.size(), "normal", "normal", "normals");
        }
        return c;
    }

    // One index of a corner, checked against the `count` elements defined so far.
    std::size_t index(std::string_view digits, std::string_view token, std::size_t count,
                      std::string_view what, std::string_view one, std::string_view many) const {
        long long value = 0;
        const char* end = digits.data() + digits.size();
        const auto [stop, error] = std::from_chars(digits.data(), end, value);
        if (error == std::errc::invalid_argument || stop != end) badCorner(token);
        const std::string range = std::string(what) + " index " + std::string(digits);
        if (error == std::errc::result_out_of_range) {
            lines.fail(range + " is out of range (" + plural(count, one, many) + ")");
        }
        if (value == 0) lines.fail(range + " is invalid: OBJ indices start at 1");
        // Positive: 1-based from the start; negative: -1 is the last one defined so far.
        const auto size = static_cast<long long>(count);
        const long long resolved = value > 0 ? value - 1 : size + value;
        if (resolved < 0 || resolved >= size) {
            lines.fail(range + " is out of range (" + plural(count, one, many) + ")");
        }
        return static_cast<std::size_t>(resolved);
    }

    void face(std::string_view arguments) {
        corners.clear();
        for (std::string_view token = nextToken(arguments); !token.empty();
             token = nextToken(arguments)) {
            if (corners.size() == kMaxFaceCorners) {
                lines.fail("a face has more than " + std::to_string(kMaxFaceCorners) +
                           " vertices, umbra's limit");
            }
            corners.push_back(corner(token));
        }
        if (corners.size() < 3) {
            lines.fail("a face needs at least 3 vertices, this one has " +
                       std::to_string(corners.size()));
        }
        if (corners.size() - 2 > kMaxModelTriangles - mesh.triangles.size()) {
            lines.fail("more than " + std::to_string(kMaxModelTriangles) +
                       " triangles, umbra's limit for a model");
        }
        // shading.md §2: vertex normals only where every corner has a usable one.
        const bool withNormals = std::all_of(corners.begin(), corners.end(), [&](const Corner& c) {
            return c.normal && normals[*c.normal];
        });
        const bool withTexcoords = std::all_of(
            corners.begin(), corners.end(), [](const Corner& c) { return c.texcoord.has_value(); });
        // A polygon becomes the fan (0, i, i + 1).
        for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
            const Corner* fan[3] = {&corners[0], &corners[i], &corners[i + 1]};
            Triangle triangle;
            std::array<vec3, 3> n;
            std::array<glm::vec2, 3> uv;
            for (std::size_t k = 0; k < 3; ++k) {
                triangle.vertices[k] = positions[fan[k]->position];
                if (withNormals) n[k] = *normals[*fan[k]->normal];
                if (withTexcoords) uv[k] = texcoords[*fan[k]->texcoord];
            }
            if (withNormals) triangle.normals = n;
            if (withTexcoords) triangle.texcoords[0] = uv;
            triangle.material = currentMaterial;
            mesh.triangles.push_back(triangle);
        }
    }

    // Names are resolved in finish(), so a usemtl may come before its mtllib.
    void useMaterial(const std::string& material) {
        const auto [slot, added] = slots.emplace(material, static_cast<int>(usedNames.size()));
        if (added) usedNames.push_back({material, lines.line()});
        currentMaterial = slot->second;
    }

    void materialLibraries(std::string_view arguments) {
        // A name with spaces in it (as some exporters write) if that file exists, else a list.
        std::vector<std::string> names;
        std::error_code error;
        if (const std::string_view whole = trim(arguments);
            whole.find_first_of(kSpaces) != std::string_view::npos &&
            std::filesystem::is_regular_file(baseDir / std::string(whole), error)) {
            names.emplace_back(whole);
        } else {
            for (std::string_view token = nextToken(arguments); !token.empty();
                 token = nextToken(arguments)) {
                names.emplace_back(token);
            }
        }
        if (names.empty()) lines.fail("mtllib needs a file name");
        for (const std::string& entry : names) {
            const std::filesystem::path file = baseDir / entry;
            if (!loadedLibraries.insert(file.lexically_normal().string()).second) continue;
            std::string text;
            try {
                text = readFileBounded(file, file.string(), kModelFileLimit);
            } catch (const InputError& error) {
                // The issue: a missing .mtl file is a warning, not an error.
                warn(lines.where() + ": " + error.what() + "; using the default material");
                libraryMissing = true;
                continue;
            }
            for (MtlMaterial& material : parseMtl(text, file.string(), warn)) {
                const std::string materialName = material.material.name;
                material.diffuseMap = texturePath(file, material.diffuseMap);
                material.emissiveMap = texturePath(file, material.emissiveMap);
                if (!library.emplace(materialName, std::move(material)).second) {
                    warn(file.string() + ": material " + quotedText(materialName) +
                         " is also defined by an earlier .mtl file, which is used");
                }
            }
        }
    }

    Mesh finish() {
        // The mesh's materials: those its faces use, in order of first use.
        int defaultIndex = -1;
        const auto defaultMaterial = [&]() {
            if (defaultIndex < 0) {
                defaultIndex = static_cast<int>(mesh.materials.size());
                Material material;  // scene-format.md's defaults
                material.name = "default";
                mesh.materials.push_back(material);
            }
            return defaultIndex;
        };
        std::vector<int> resolved(usedNames.size(), -1);
        for (Triangle& triangle : mesh.triangles) {
            const int slot = triangle.material;
            if (slot < 0) {
                triangle.material = defaultMaterial();
                continue;
            }
            const auto s = static_cast<std::size_t>(slot);
            if (resolved[s] < 0) {
                const auto& [material, line] = usedNames[s];
                if (const auto found = library.find(material); found != library.end()) {
                    resolved[s] = static_cast<int>(mesh.materials.size());
                    mesh.materials.push_back(withTextures(found->second));
                } else {
                    // After a missing .mtl file its warning says it all.
                    if (!libraryMissing) {
                        warn(fileName + ":" + std::to_string(line) + ": material " +
                             quotedText(material) + " is not defined by any .mtl file; using the " +
                             "default material");
                    }
                    resolved[s] = defaultMaterial();
                }
            }
            triangle.material = resolved[s];
        }
        return std::move(mesh);
    }

    // A map's file is named relative to the .mtl file that names it.
    static std::string texturePath(const std::filesystem::path& mtlFile, const std::string& map) {
        return map.empty() ? map : (mtlFile.parent_path() / map).string();
    }

    Material withTextures(const MtlMaterial& source) {
        Material material = source.material;
        material.diffuseTexture.texture = texture(source.diffuseMap, source.diffuseWrap);
        material.emissiveTexture.texture = texture(source.emissiveMap, source.emissiveWrap);
        return material;
    }

    // The index in mesh.textures of the texture of `file` (each file decoded once), or -1
    // when there is none or it cannot be read.
    int texture(const std::string& file, Wrap wrap) {
        if (file.empty()) return -1;
        const auto [slot, added] = textureSlots.emplace(std::pair(file, wrap), -1);
        if (!added) return slot->second;
        int image = -1;
        if (const auto known = imageSlots.find(file); known != imageSlots.end()) {
            image = known->second;
        } else {
            std::string bytes;
            try {
                bytes = readFileBounded(file, file, kModelFileLimit);
            } catch (const InputError& error) {
                warn(std::string(error.what()) + "; the material keeps its colour");
                imageSlots.emplace(file, -1);
                return -1;
            }
            image = static_cast<int>(mesh.images.size());
            mesh.images.push_back(decodeImage(bytes, file));
            decodedTexels += mesh.images.back().rgba.size() / 4;
            if (decodedTexels > kMaxModelTexels) {
                failInput(fileName,
                          "the model's textures have more than 2^28 texels, umbra's limit");
            }
            imageSlots.emplace(file, image);
        }
        if (image < 0) return -1;
        slot->second = static_cast<int>(mesh.textures.size());
        mesh.textures.push_back(Texture{image, wrap, wrap});
        return slot->second;
    }

    LineReader lines;
    const std::string& fileName;
    const std::filesystem::path& baseDir;
    const Warnings& warn;
    IgnoredStatements ignored;

    std::vector<vec3> positions;
    std::vector<glm::vec2> texcoords;
    std::vector<std::optional<vec3>> normals;  // absent: unusable (zero length)
    std::vector<Corner> corners;               // of the face being read

    // usemtl names in order of first use (with its line), and their slot numbers; faces
    // hold the slot (-1: none yet) until finish() turns it into a material index.
    std::vector<std::pair<std::string, std::size_t>> usedNames;
    std::map<std::string, int, std::less<>> slots;
    int currentMaterial = -1;

    std::map<std::string, MtlMaterial, std::less<>> library;  // every .mtl file's materials
    std::set<std::string> loadedLibraries;
    std::map<std::string, int> imageSlots;  // texture file -> mesh.images index, -1: unreadable
    std::map<std::pair<std::string, Wrap>, int> textureSlots;
    std::uint64_t decodedTexels = 0;
    bool libraryMissing = false;

    Mesh mesh;
};

}  // namespace

std::vector<MtlMaterial> parseMtl(std::string_view text, const std::string& fileName,
                                  const Warnings& warn) {
    LineReader lines(text, fileName);
    IgnoredStatements ignored(warn);
    std::vector<MtlMaterial> materials;
    std::set<std::string, std::less<>> names;
    bool skipping = false;  // inside a repeated newmtl, whose first definition stays
    bool warnedMaps = false;
    bool warnedOptions = false;
    // What takes effect when a material ends, whatever the order of its statements (Ka after
    // Kd, illum before the Ks and Tf it uses).
    bool hasAmbient = false;  // scene-format.md: ambient defaults to the diffuse colour
    int illum = 0;            // absent: changes nothing, as 0, 1 and 2
    vec3 transmission{1.0f};  // Tf; shading.md §8: (1, 1, 1) when illum needs it
    const auto finishMaterial = [&]() {
        if (skipping || materials.empty()) return;
        Material& m = materials.back().material;
        if (!hasAmbient) m.ambient = m.diffuse;
        applyIllum(m, illum, transmission);
    };

    std::string_view keyword;
    std::string_view arguments;
    while (lines.next(keyword, arguments)) {
        if (keyword == "newmtl") {
            finishMaterial();
            const std::string material = name(arguments, keyword, lines);
            skipping = !names.insert(material).second;
            hasAmbient = false;
            illum = 0;
            transmission = vec3(1.0f);
            if (skipping) {
                warn(lines.where() + ": material " + quotedText(material) +
                     " is defined twice; the first definition is used");
                continue;
            }
            materials.emplace_back();
            materials.back().material.name = material;
            continue;
        }
        const bool mapped = keyword == "Ka" || keyword == "Kd" || keyword == "Ks" ||
                            keyword == "Ke" || keyword == "Ns" || keyword == "d" ||
                            keyword == "Tr" || keyword == "Ni" || keyword == "Tf" ||
                            keyword == "illum";
        if (keyword == "map_Kd" || keyword == "map_Ke") {
            if (materials.empty()) lines.fail(std::string(keyword) + " comes before any newmtl");
            bool optionsIgnored = false;
            Wrap wrap = Wrap::Repeat;
            const std::string file = textureMap(arguments, keyword, lines, wrap, optionsIgnored);
            if (optionsIgnored && !warnedOptions) {
                warn(lines.where() + ": ignoring texture map options other than -clamp");
            }
            warnedOptions = warnedOptions || optionsIgnored;
            if (skipping) continue;
            MtlMaterial& m = materials.back();
            (keyword == "map_Kd" ? m.diffuseMap : m.emissiveMap) = file;
            (keyword == "map_Kd" ? m.diffuseWrap : m.emissiveWrap) = wrap;
            continue;
        }
        if (isTextureStatement(keyword)) {
            if (!warnedMaps) {
                warn(lines.where() + ": umbra reads map_Kd and map_Ke only: ignoring " +
                     std::string(keyword) + " and the file's other texture maps");
            }
            warnedMaps = true;
            continue;
        }
        if (!mapped) {
            ignored.ignore(keyword, lines);
            continue;
        }
        if (materials.empty()) lines.fail(std::string(keyword) + " comes before any newmtl");
        Material scratch;
        Material& m = skipping ? scratch : materials.back().material;  // a repeat is still checked
        if (keyword == "Ka") {
            m.ambient = colour(arguments, keyword, lines);
            hasAmbient = true;
        } else if (keyword == "Kd") {
            m.diffuse = colour(arguments, keyword, lines);
        } else if (keyword == "Ks") {
            m.specular = colour(arguments, keyword, lines);
        } else if (keyword == "Ke") {
            m.emissive = colour(arguments, keyword, lines);
        } else if (keyword == "Ns") {
            m.shininess = single(arguments, keyword, lines);
            if (m.shininess < 0.0f) lines.fail("Ns must not be negative");
        } else if (keyword == "d" || keyword == "Tr") {
            // shading.md §8: coverage d (Tr = 1 - d) below 1 blends; the last one written wins.
            const float value = fraction(arguments, keyword, lines);
            m.alpha = keyword == "d" ? value : 1.0f - value;
            m.alphaMode = m.alpha < 1.0f ? AlphaMode::Blend : AlphaMode::Opaque;
        } else if (keyword == "Ni") {
            m.ior = single(arguments, keyword, lines);
            if (!(m.ior > 0.0f)) lines.fail("Ni must be > 0");
        } else if (keyword == "Tf") {
            transmission = colour(arguments, keyword, lines);
            if (glm::any(glm::greaterThan(transmission, vec3(1.0f)))) {
                lines.fail("Tf must not exceed 1");
            }
        } else {
            const float value = single(arguments, keyword, lines);
            if (std::trunc(value) != value) lines.fail("illum must be an integer");
            // Only 3 to 7 mean anything (applyIllum); any other integer is kept as 0.
            illum = value >= 3.0f && value <= 7.0f ? static_cast<int>(value) : 0;
        }
    }
    finishMaterial();
    return materials;
}

Mesh parseObj(std::string_view text, const std::string& fileName,
              const std::filesystem::path& baseDir, const Warnings& warn) {
    return ObjReader(text, fileName, baseDir, warn).read();
}

Mesh loadObj(const std::filesystem::path& file, const Warnings& warn) {
    return parseObj(readFileBounded(file, file.string(), kModelFileLimit), file.string(),
                    file.parent_path(), warn);
}

}  // namespace umbra
