// The glTF accessor reader on models built in memory: no file, no tinygltf parsing, only
// the bytes of a buffer and the accessors and views over them (glTF 2.0 §3.6).
#include "scene/gltf_accessors.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/errors.h"

namespace umbra {
namespace {

// The bytes of `values`, one after the other, as a glTF buffer holds them (little-endian,
// as the machines umbra runs on).
template <typename T>
void append(std::vector<unsigned char>& bytes, const std::vector<T>& values) {
    for (const T value : values) {
        unsigned char raw[sizeof(T)];
        std::memcpy(raw, &value, sizeof(T));
        bytes.insert(bytes.end(), raw, raw + sizeof(T));
    }
}

// A model of one buffer holding `bytes`, with one buffer view over all of it.
tinygltf::Model modelOver(const std::vector<unsigned char>& bytes, std::size_t byteStride = 0) {
    tinygltf::Model model;
    tinygltf::Buffer buffer;
    buffer.data = bytes;
    model.buffers.push_back(buffer);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteLength = bytes.size();
    view.byteStride = byteStride;
    model.bufferViews.push_back(view);
    return model;
}

// Adds an accessor of `count` elements over buffer view `view` and returns its index.
int addAccessor(tinygltf::Model& model, int componentType, int type, std::size_t count,
                std::size_t byteOffset = 0, bool normalized = false, int view = 0) {
    tinygltf::Accessor accessor;
    accessor.bufferView = view;
    accessor.componentType = componentType;
    accessor.type = type;
    accessor.count = count;
    accessor.byteOffset = byteOffset;
    accessor.normalized = normalized;
    model.accessors.push_back(accessor);
    return static_cast<int>(model.accessors.size()) - 1;
}

// The message of the InputError that `read` throws, or "" and a failure when none.
template <typename Read>
std::string errorOf(Read read) {
    try {
        read();
        ADD_FAILURE() << "no error";
    } catch (const InputError& error) {
        return error.what();
    }
    return {};
}

TEST(GltfAccessors, FloatVec3ElementsInOrder) {
    std::vector<unsigned char> bytes;
    append<float>(bytes, {1.0f, 2.0f, 3.0f, -4.5f, 0.25f, 1e30f});
    tinygltf::Model model = modelOver(bytes);
    const int index = addAccessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 2);
    const AccessorReader reader(model, "m.gltf");
    EXPECT_EQ(reader.floats(index, 3, "POSITION"),
              (std::vector<double>{1.0, 2.0, 3.0, -4.5, 0.25, static_cast<double>(1e30f)}));
    EXPECT_EQ(reader.components(index, "POSITION"), 3);
}

TEST(GltfAccessors, NormalizedUnsignedBytesAndShortsMapToZeroToOne) {
    std::vector<unsigned char> bytes;
    append<std::uint8_t>(bytes, {0, 255, 51, 0});  // the last one pads to 4 bytes
    append<std::uint16_t>(bytes, {0, 65535, 13107});
    tinygltf::Model model = modelOver(bytes);
    const int u8 = addAccessor(model, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_SCALAR,
                               3, 0, /*normalized=*/true);
    const int u16 = addAccessor(model, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR,
                                3, 4, /*normalized=*/true);
    const int raw = addAccessor(model, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_SCALAR,
                                3, 0, /*normalized=*/false);
    const AccessorReader reader(model, "m.gltf");
    EXPECT_EQ(reader.floats(u8, 1, "TEXCOORD_0"), (std::vector<double>{0.0, 1.0, 51.0 / 255.0}));
    EXPECT_EQ(reader.floats(u16, 1, "TEXCOORD_0"),
              (std::vector<double>{0.0, 1.0, 13107.0 / 65535.0}));
    EXPECT_EQ(reader.floats(raw, 1, "TEXCOORD_0"), (std::vector<double>{0.0, 255.0, 51.0}));
}

TEST(GltfAccessors, NormalizedSignedBytesMapToMinusOneToOne) {
    std::vector<unsigned char> bytes;
    append<std::int8_t>(bytes, {-128, -127, 127, 0});
    tinygltf::Model model = modelOver(bytes);
    const int index = addAccessor(model, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_TYPE_VEC4, 1, 0,
                                  /*normalized=*/true);
    const AccessorReader reader(model, "m.gltf");
    // glTF 2.0: max(c / 127, -1), so -128 and -127 are both -1.
    EXPECT_EQ(reader.floats(index, 4, "NORMAL"), (std::vector<double>{-1.0, -1.0, 1.0, 0.0}));
}

TEST(GltfAccessors, InterleavedAttributesFollowTheViewsStride) {
    // position, normal, position, normal: byteStride 24, normals 12 bytes in.
    std::vector<unsigned char> bytes;
    append<float>(bytes, {1, 2, 3, 0, 0, 1, 4, 5, 6, 0, 1, 0});
    tinygltf::Model model = modelOver(bytes, 24);
    const int positions = addAccessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 2);
    const int normals =
        addAccessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 2, 12);
    const AccessorReader reader(model, "m.gltf");
    EXPECT_EQ(reader.floats(positions, 3, "POSITION"), (std::vector<double>{1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(reader.floats(normals, 3, "NORMAL"), (std::vector<double>{0, 0, 1, 0, 1, 0}));
}

TEST(GltfAccessors, SparseValuesReplaceTheirElements) {
    // Base values 1 2 3 4 (bytes 0-15), sparse indices 1 and 3 as unsigned bytes (view 1),
    // sparse values 20 and 40 (view 2).
    std::vector<unsigned char> bytes;
    append<float>(bytes, {1, 2, 3, 4});
    append<std::uint8_t>(bytes, {1, 3, 0, 0});
    append<float>(bytes, {20, 40});
    tinygltf::Model model = modelOver(bytes);
    model.bufferViews[0].byteLength = 16;
    for (const auto& [offset, length] : {std::pair<std::size_t, std::size_t>{16, 4}, {20, 8}}) {
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = offset;
        view.byteLength = length;
        model.bufferViews.push_back(view);
    }
    const int index = addAccessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, 4);
    auto& sparse = model.accessors[static_cast<std::size_t>(index)].sparse;
    sparse.isSparse = true;
    sparse.count = 2;
    sparse.indices.bufferView = 1;
    sparse.indices.byteOffset = 0;
    sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    sparse.values.bufferView = 2;
    sparse.values.byteOffset = 0;
    const AccessorReader reader(model, "m.gltf");
    EXPECT_EQ(reader.floats(index, 1, "weights"), (std::vector<double>{1, 20, 3, 40}));

    // Without a buffer view the base is zeros (glTF 2.0 §3.6.2.3).
    model.accessors[static_cast<std::size_t>(index)].bufferView = -1;
    EXPECT_EQ(AccessorReader(model, "m.gltf").floats(index, 1, "weights"),
              (std::vector<double>{0, 20, 0, 40}));

    // A sparse index past the accessor's elements is refused.
    bytes[16] = 9;
    model.buffers[0].data = bytes;
    const std::string message =
        errorOf([&] { AccessorReader(model, "m.gltf").floats(index, 1, "weights"); });
    EXPECT_EQ(message, "m.gltf: accessor 0 (weights): sparse index 9 is past its 4 elements");
}

// README "Limits": an accessor or sparse block that claims more elements than its 16-byte
// buffer holds is refused by its ranges, checked before anything is allocated for it.
TEST(GltfAccessors, ClaimsBeyondTheBufferAreRefusedBeforeAllocating) {
    std::vector<unsigned char> bytes;
    append<float>(bytes, {1, 2, 3, 4});
    tinygltf::Model model = modelOver(bytes);
    const int huge = addAccessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                 std::size_t{1} << 31);
    EXPECT_EQ(errorOf([&] { AccessorReader(model, "m.gltf").floats(huge, 3, "POSITION"); }),
              "m.gltf: accessor 0 has more than 2^26 elements");
    const int most = addAccessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                 std::size_t{1} << 26);
    EXPECT_EQ(errorOf([&] { AccessorReader(model, "m.gltf").floats(most, 3, "POSITION"); }),
              "m.gltf: accessor 1 (POSITION) reads past the end of buffer view 0 (805306368 > "
              "16 bytes)");

    // Zeros (no buffer view) cost nothing in the file: at most 65536, or the buffers' bytes.
    auto& zeros = model.accessors[static_cast<std::size_t>(most)];
    zeros.bufferView = -1;
    EXPECT_EQ(errorOf([&] { AccessorReader(model, "m.gltf").floats(most, 3, "POSITION"); }),
              "m.gltf: accessor 1 (POSITION) has 67108864 elements and no buffer view, more than "
              "the larger of 65536 and the 16 bytes of the model's buffers");
    zeros.type = TINYGLTF_TYPE_SCALAR;
    zeros.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    EXPECT_EQ(errorOf([&] { AccessorReader(model, "m.gltf").indices(most); }),
              "m.gltf: accessor 1 (indices) has 67108864 elements and no buffer view, more than "
              "the larger of 65536 and the 16 bytes of the model's buffers");
    zeros.type = TINYGLTF_TYPE_VEC3;
    zeros.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;

    // A sparse block of 65536 indices and values over those 16 bytes.
    zeros.count = 65536;
    zeros.sparse.isSparse = true;
    zeros.sparse.count = 65536;
    zeros.sparse.indices.bufferView = 0;
    zeros.sparse.indices.byteOffset = 0;
    zeros.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    zeros.sparse.values.bufferView = 0;
    zeros.sparse.values.byteOffset = 0;
    EXPECT_EQ(errorOf([&] { AccessorReader(model, "m.gltf").floats(most, 3, "POSITION"); }),
              "m.gltf: accessor 1 (POSITION) sparse values reads past the end of buffer view 0 "
              "(786432 > 16 bytes)");
    zeros.sparse.count = 1 << 30;
    EXPECT_EQ(errorOf([&] { AccessorReader(model, "m.gltf").floats(most, 3, "POSITION"); }),
              "m.gltf: accessor 1 (POSITION): sparse count is out of range");
    // The sparse indices' range too, when the values are there (65536 floats in view 1).
    zeros.sparse.count = 65536;
    zeros.type = TINYGLTF_TYPE_SCALAR;
    model.buffers[0].data.resize(std::size_t{256} << 10);
    tinygltf::BufferView wide = model.bufferViews[0];
    wide.byteLength = std::size_t{256} << 10;
    model.bufferViews.push_back(wide);
    zeros.sparse.values.bufferView = 1;
    EXPECT_EQ(errorOf([&] { AccessorReader(model, "m.gltf").floats(most, 1, "weights"); }),
              "m.gltf: accessor 1 (weights) sparse indices reads past the end of buffer view 0 "
              "(262144 > 16 bytes)");
}

TEST(GltfAccessors, IndicesOfEachUnsignedType) {
    std::vector<unsigned char> bytes;
    append<std::uint8_t>(bytes, {0, 1, 2, 0});
    append<std::uint16_t>(bytes, {2, 65535});
    append<std::uint32_t>(bytes, {7, 4000000000u});
    tinygltf::Model model = modelOver(bytes);
    const int u8 =
        addAccessor(model, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_SCALAR, 3);
    const int u16 =
        addAccessor(model, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, 2, 4);
    const int u32 =
        addAccessor(model, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, 2, 8);
    const int signedShorts =
        addAccessor(model, TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_TYPE_SCALAR, 2, 4);
    const AccessorReader reader(model, "m.gltf");
    EXPECT_EQ(reader.indices(u8), (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(reader.indices(u16), (std::vector<std::uint32_t>{2, 65535}));
    EXPECT_EQ(reader.indices(u32), (std::vector<std::uint32_t>{7, 4000000000u}));
    EXPECT_EQ(errorOf([&] { reader.indices(signedShorts); }),
              "m.gltf: accessor 3 (indices) must be unsigned bytes, shorts or ints");
}

TEST(GltfAccessors, ReadsOutsideTheirViewOrBufferAreRefused) {
    std::vector<unsigned char> bytes;
    append<float>(bytes, {1, 2, 3, 4, 5, 6});
    tinygltf::Model model = modelOver(bytes);
    const int tooMany = addAccessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3);
    const int offset = addAccessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 2, 4);
    const AccessorReader reader(model, "m.gltf");
    EXPECT_EQ(errorOf([&] { reader.floats(tooMany, 3, "POSITION"); }),
              "m.gltf: accessor 0 (POSITION) reads past the end of buffer view 0 (36 > 24 bytes)");
    EXPECT_EQ(errorOf([&] { reader.floats(offset, 3, "POSITION"); }),
              "m.gltf: accessor 1 (POSITION) reads past the end of buffer view 0 (28 > 24 bytes)");
    EXPECT_EQ(errorOf([&] { reader.floats(5, 3, "POSITION"); }),
              "m.gltf: POSITION names accessor 5, but the file has 2");
    EXPECT_EQ(errorOf([&] { reader.floats(tooMany, 2, "TEXCOORD_0"); }),
              "m.gltf: accessor 0 (TEXCOORD_0) must have 2 components");

    // A view longer than its buffer, and a stride shorter than an element.
    model.bufferViews[0].byteLength = 28;
    EXPECT_EQ(errorOf([&] { AccessorReader(model, "m.gltf").floats(offset, 3, "POSITION"); }),
              "m.gltf: buffer view 0 points outside buffer 0 (bytes 0 + 28 of 24)");
    model.bufferViews[0].byteLength = 24;
    model.bufferViews[0].byteStride = 8;
    EXPECT_EQ(errorOf([&] { AccessorReader(model, "m.gltf").floats(offset, 3, "POSITION"); }),
              "m.gltf: buffer view 0 has a byteStride of 8, less than the 12 bytes of accessor 1 "
              "(POSITION)");
}

}  // namespace
}  // namespace umbra
