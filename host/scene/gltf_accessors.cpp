// Accessors read by hand: tinygltf 2.7.0 parses the JSON and loads the buffers but checks
// neither indices nor byte ranges, so every index, offset, stride and count is checked here
// against what the model holds before it is used.
#include "scene/gltf_accessors.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <utility>

#include "scene/scene_files.h"

namespace umbra {
namespace {

int componentsOf(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        case TINYGLTF_TYPE_MAT4:
            return 16;  // columns of 4, never padded (§3.6.2.4 pads only MAT2, MAT3)
        default:
            return 0;
    }
}

// One component; glTF's normalized integers map to [0, 1] or [-1, 1].
template <typename T>
double decode(const unsigned char* p, bool normalized) {
    T v;
    std::memcpy(&v, p, sizeof v);
    if (!normalized) return static_cast<double>(v);
    return std::max(static_cast<double>(v) / std::numeric_limits<T>::max(), -1.0);
}

double component(const unsigned char* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return decode<std::int8_t>(p, normalized);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return decode<std::uint8_t>(p, normalized);
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return decode<std::int16_t>(p, normalized);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return decode<std::uint16_t>(p, normalized);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return decode<std::uint32_t>(p, normalized);
        default:
            return decode<float>(p, false);
    }
}

}  // namespace

void AccessorReader::fail(const std::string& what) const {
    failInput(fileName, what);
}

// The accessor's elements as `components` numbers each (normalized integers mapped to
// [0, 1] or [-1, 1]), sparse substitution applied. `what` names it in messages.
std::vector<double> AccessorReader::floats(int index, int components,
                                           const std::string& what) const {
    const tinygltf::Accessor& accessor = checkedAccessor(index, what);
    const std::string name = "accessor " + std::to_string(index) + " (" + what + ")";
    if (componentsOf(accessor.type) != components) {
        fail(name + " must have " + std::to_string(components) + " components");
    }
    const std::size_t numbers = accessor.count * static_cast<std::size_t>(components);
    if (numbers > kMaxAccessorNumbers) fail(name + " has more than 2^28 numbers");
    spend(numbers, name);
    const int size = componentSize(accessor.componentType, name);
    const std::size_t element = static_cast<std::size_t>(size * components);
    // Every range (the view's, the sparse block's indices and values) is checked before the
    // values are allocated: a count that the buffers do not hold costs nothing.
    std::pair<const unsigned char*, std::size_t> view{nullptr, 0};
    if (accessor.bufferView >= 0) {
        view = elements(accessor.bufferView, accessor.byteOffset, accessor.count, element, true,
                        name);
    } else {
        checkZeros(accessor, name);
    }
    std::vector<std::uint32_t> targets;
    std::pair<const unsigned char*, std::size_t> substitutes{nullptr, 0};
    if (accessor.sparse.isSparse) {
        const auto& sparse = accessor.sparse;
        if (sparse.count < 0 || static_cast<std::size_t>(sparse.count) > accessor.count) {
            fail(name + ": sparse count is out of range");
        }
        if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) {
            fail(name + ": a sparse byteOffset is negative");
        }
        const auto count = static_cast<std::size_t>(sparse.count);
        substitutes =
            elements(sparse.values.bufferView, static_cast<std::size_t>(sparse.values.byteOffset),
                     count, element, false, name + " sparse values");
        targets =
            integers(sparse.indices.bufferView, static_cast<std::size_t>(sparse.indices.byteOffset),
                     count, sparse.indices.componentType, name + " sparse indices");
    }
    std::vector<double> values(accessor.count * static_cast<std::size_t>(components), 0.0);
    if (accessor.bufferView >= 0) {
        const auto [data, stride] = view;
        for (std::size_t i = 0; i < accessor.count; ++i) {
            for (int c = 0; c < components; ++c) {
                values[i * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] =
                    component(data + i * stride + static_cast<std::size_t>(c * size),
                              accessor.componentType, accessor.normalized);
            }
        }
    }
    const auto [data, stride] = substitutes;
    for (std::size_t k = 0; k < targets.size(); ++k) {
        if (targets[k] >= accessor.count) {
            fail(name + ": sparse index " + std::to_string(targets[k]) + " is past its " +
                 std::to_string(accessor.count) + " elements");
        }
        for (int c = 0; c < components; ++c) {
            values[targets[k] * static_cast<std::size_t>(components) +
                   static_cast<std::size_t>(c)] =
                component(data + k * stride + static_cast<std::size_t>(c * size),
                          accessor.componentType, accessor.normalized);
        }
    }
    return values;
}

// An index accessor: SCALAR of unsigned byte, short or int.
std::vector<std::uint32_t> AccessorReader::indices(int index) const {
    const tinygltf::Accessor& accessor = checkedAccessor(index, "indices");
    const std::string name = "accessor " + std::to_string(index) + " (indices)";
    if (accessor.type != TINYGLTF_TYPE_SCALAR) fail(name + " must be SCALAR");
    if (accessor.sparse.isSparse) {
        // Rare for indices: read them as numbers, which are exact below 2^53.
        const std::vector<double> values = floats(index, 1, "indices");
        std::vector<std::uint32_t> result(values.size());
        for (std::size_t i = 0; i < values.size(); ++i)
            result[i] = static_cast<std::uint32_t>(values[i]);
        if (accessor.normalized) fail(name + " must not be normalized");
        return result;
    }
    if (accessor.bufferView < 0) {
        checkZeros(accessor, name);
        return std::vector<std::uint32_t>(accessor.count, 0);
    }
    return integers(accessor.bufferView, accessor.byteOffset, accessor.count,
                    accessor.componentType, name);
}

// Reads are counted before they allocate, so that a file naming one large accessor many
// times (from node instances, morph targets, animation channels) is refused in time.
void AccessorReader::spend(std::size_t numbers, const std::string& name) const {
    numbersRead += numbers;
    if (numbersRead > budget) {
        fail("the model reads more than " + std::to_string(budget) +
             " numbers from its accessors (at " + name +
             "; an accessor read for many node instances, morph targets or channels)");
    }
}

// README "Limits": zeros cost nothing in the file, so their count is bounded by what the
// file brings, before they are allocated.
void AccessorReader::checkZeros(const tinygltf::Accessor& accessor, const std::string& name) const {
    if (bufferBytes == 0) {
        for (const tinygltf::Buffer& buffer : model.buffers) bufferBytes += buffer.data.size();
    }
    if (accessor.count > std::max(kMaxZeroAccessorCount, bufferBytes)) {
        fail(name + " has " + std::to_string(accessor.count) +
             " elements and no buffer view, more than the larger of 65536 and the " +
             std::to_string(bufferBytes) + " bytes of the model's buffers");
    }
}

int AccessorReader::components(int index, const std::string& what) const {
    return componentsOf(checkedAccessor(index, what).type);
}

const tinygltf::Accessor& AccessorReader::checkedAccessor(int index,
                                                          const std::string& what) const {
    if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) {
        fail(what + " names accessor " + std::to_string(index) + ", but the file has " +
             std::to_string(model.accessors.size()));
    }
    const tinygltf::Accessor& accessor = model.accessors[static_cast<std::size_t>(index)];
    if (accessor.count > kMaxAccessorCount) {
        fail("accessor " + std::to_string(index) + " has more than 2^26 elements");
    }
    return accessor;
}

int AccessorReader::componentSize(int type, const std::string& name) const {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            fail(name + " has an unknown componentType " + std::to_string(type));
    }
}

// The start of `count` elements of `element` bytes at `offset` in a buffer view, and
// their stride (the view's byteStride where `strided`), all inside the view and its
// buffer.
std::pair<const unsigned char*, std::size_t> AccessorReader::elements(
    int viewIndex, std::size_t offset, std::size_t count, std::size_t element, bool strided,
    const std::string& name) const {
    if (viewIndex < 0 || static_cast<std::size_t>(viewIndex) >= model.bufferViews.size()) {
        fail(name + " names buffer view " + std::to_string(viewIndex) + ", but the file has " +
             std::to_string(model.bufferViews.size()));
    }
    const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(viewIndex)];
    const std::string viewName = "buffer view " + std::to_string(viewIndex);
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size()) {
        fail(viewName + " names buffer " + std::to_string(view.buffer) + ", but the file has " +
             std::to_string(model.buffers.size()));
    }
    const std::size_t bufferSize = model.buffers[static_cast<std::size_t>(view.buffer)].data.size();
    if (view.byteOffset > bufferSize || view.byteLength > bufferSize - view.byteOffset) {
        fail(viewName + " points outside buffer " + std::to_string(view.buffer) + " (bytes " +
             std::to_string(view.byteOffset) + " + " + std::to_string(view.byteLength) + " of " +
             std::to_string(bufferSize) + ")");
    }
    std::size_t stride = element;
    if (strided && view.byteStride != 0) {
        if (view.byteStride < element) {
            fail(viewName + " has a byteStride of " + std::to_string(view.byteStride) +
                 ", less than the " + std::to_string(element) + " bytes of " + name);
        }
        stride = view.byteStride;
    }
    if (count > 0) {
        // count <= 2^26 and stride <= 2^32: no overflow in 64 bits.
        const std::uint64_t end =
            std::uint64_t{offset} + std::uint64_t{count - 1} * stride + element;
        if (offset > view.byteLength || end > view.byteLength) {
            fail(name + " reads past the end of " + viewName + " (" + std::to_string(end) + " > " +
                 std::to_string(view.byteLength) + " bytes)");
        }
    }
    const auto& data = model.buffers[static_cast<std::size_t>(view.buffer)].data;
    return {data.data() + view.byteOffset + offset, stride};
}

std::vector<std::uint32_t> AccessorReader::integers(int viewIndex, std::size_t offset,
                                                    std::size_t count, int type,
                                                    const std::string& name) const {
    if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
        fail(name + " must be unsigned bytes, shorts or ints");
    }
    const auto size = static_cast<std::size_t>(componentSize(type, name));
    spend(count, name);
    if (count == 0) return {};
    // The range first: a count that the view does not hold costs nothing.
    const auto [data, stride] = elements(viewIndex, offset, count, size, true, name);
    std::vector<std::uint32_t> result(count);
    for (std::size_t i = 0; i < count; ++i) {
        result[i] = static_cast<std::uint32_t>(component(data + i * stride, type, false));
    }
    return result;
}

}  // namespace umbra
