#pragma once
// Small glTF files written by tests: one base64 data-URI buffer that accessors are appended
// to, each in a buffer view of its own, and the JSON around them given as text, so that the
// numbers a test expects follow from the file by hand.
#include <cstring>
#include <initializer_list>
#include <string>
#include <vector>

namespace umbra::test {

inline std::string base64(const std::string& bytes) {
    static const char* kAlphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const auto a = static_cast<unsigned char>(bytes[i]);
        const auto b = static_cast<unsigned char>(bytes[i + 1]);
        const auto c = static_cast<unsigned char>(bytes[i + 2]);
        out += kAlphabet[a >> 2];
        out += kAlphabet[((a & 3) << 4) | (b >> 4)];
        out += kAlphabet[((b & 15) << 2) | (c >> 6)];
        out += kAlphabet[c & 63];
    }
    if (i + 1 == bytes.size()) {
        const auto a = static_cast<unsigned char>(bytes[i]);
        out += kAlphabet[a >> 2];
        out += kAlphabet[(a & 3) << 4];
        out += "==";
    } else if (i + 2 == bytes.size()) {
        const auto a = static_cast<unsigned char>(bytes[i]);
        const auto b = static_cast<unsigned char>(bytes[i + 1]);
        out += kAlphabet[a >> 2];
        out += kAlphabet[((a & 3) << 4) | (b >> 4)];
        out += kAlphabet[(b & 15) << 2];
        out += "=";
    }
    return out;
}

// glTF componentType numbers.
inline constexpr int kByte = 5120;
inline constexpr int kUnsignedByte = 5121;
inline constexpr int kShort = 5122;
inline constexpr int kUnsignedShort = 5123;
inline constexpr int kFloat = 5126;

class GltfBuilder {
public:
    // Appends `values` (of C++ type T, glTF `componentType`) as one buffer view and one accessor
    // of `count` elements of `type` ("VEC3"), with `extra` JSON members ("normalized":true);
    // returns the accessor's index.
    template <typename T>
    int accessor(std::initializer_list<T> values, int componentType, const std::string& type,
                 std::size_t count, const std::string& extra = "") {
        const int bufferView = view(values);
        return raw(R"({"bufferView":)" + std::to_string(bufferView) + R"(,"componentType":)" +
                   std::to_string(componentType) + R"(,"count":)" + std::to_string(count) +
                   R"(,"type":")" + type + "\"" + (extra.empty() ? "" : "," + extra) + "}");
    }

    // Appends the values as a buffer view only (for sparse indices and values); returns its
    // index.
    template <typename T>
    int view(std::initializer_list<T> values) {
        while (bytes.size() % 4 != 0) bytes += '\0';
        const std::size_t offset = bytes.size();
        for (T v : values) {
            char raw[sizeof(T)];
            std::memcpy(raw, &v, sizeof(T));
            bytes.append(raw, sizeof(T));
        }
        views.push_back(R"({"buffer":0,"byteOffset":)" + std::to_string(offset) +
                        R"(,"byteLength":)" + std::to_string(bytes.size() - offset) + "}");
        return static_cast<int>(views.size()) - 1;
    }

    // An accessor written out in full; returns its index.
    int raw(const std::string& json) {
        accessors.push_back(json);
        return static_cast<int>(accessors.size()) - 1;
    }

    // The file: `members` (the scenes, nodes, meshes, ... as JSON members, without braces),
    // and the buffer, views and accessors.
    std::string file(const std::string& members) const {
        const auto join = [](const std::vector<std::string>& items) {
            std::string text;
            for (const std::string& item : items) text += (text.empty() ? "" : ",") + item;
            return text;
        };
        return R"({"asset":{"version":"2.0"},)" + members + R"(,"buffers":[{"byteLength":)" +
               std::to_string(bytes.size()) + R"(,"uri":"data:application/octet-stream;base64,)" +
               base64(bytes) + R"("}],"bufferViews":[)" + join(views) + R"(],"accessors":[)" +
               join(accessors) + "]}";
    }

private:
    std::string bytes;
    std::vector<std::string> views;
    std::vector<std::string> accessors;
};

}  // namespace umbra::test
