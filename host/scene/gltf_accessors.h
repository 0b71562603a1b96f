#pragma once
// glTF 2.0 accessors (§3.6): the bytes of a model's buffers in, numbers out. Every accessor,
// buffer view and buffer is checked before a byte is read, so any model is either read or
// refused with one InputError "<file>: <what>". Works on a tinygltf::Model in memory: no
// file is read here.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scene/tinygltf.h"

namespace umbra {

// A bound on the elements of one accessor.
inline constexpr std::size_t kMaxAccessorCount = std::size_t{1} << 26;
// A bound on the numbers of one accessor read as floats (2 GiB of doubles): 2^26 VEC4s, or
// 2^24 MAT4s.
inline constexpr std::size_t kMaxAccessorNumbers = std::size_t{1} << 28;
// A bound on the elements of an accessor without a buffer view (zeros, perhaps with sparse
// substitutes), which cost nothing in the file: the larger of this and the bytes of the
// model's buffers, so that what they allocate grows with the file.
inline constexpr std::size_t kMaxZeroAccessorCount = std::size_t{1} << 16;
// A bound on the numbers one reader reads in all: a file that names a large accessor from
// many node instances, morph targets or animation channels is refused rather than read for
// hours.
inline constexpr std::size_t kMaxModelNumbers = std::size_t{1} << 31;

class AccessorReader {
public:
    // `fileName` names the model in messages; `model` must outlive the reader. All its reads
    // together bring at most `budget` numbers (elements times components).
    AccessorReader(const tinygltf::Model& model, std::string fileName,
                   std::size_t budget = kMaxModelNumbers)
        : model(model), fileName(std::move(fileName)), budget(budget) {}

    [[noreturn]] void fail(const std::string& what) const;

    // Accessor `index`'s elements as `components` numbers each (16 for MAT4), in order
    // (normalized integers mapped to [0, 1] or [-1, 1]; byteStride and sparse substitution
    // applied). `what` names it in messages ("POSITION").
    std::vector<double> floats(int index, int components, const std::string& what) const;

    // An index accessor: SCALAR of unsigned byte, short or int.
    std::vector<std::uint32_t> indices(int index) const;

    // The components per element of accessor `index` (SCALAR 1 to VEC4 4, MAT4 16 in column
    // order; 0 for MAT2 and MAT3).
    int components(int index, const std::string& what) const;

    // Accessor `index` itself, its index and element count checked, for a caller's own checks
    // of its componentType or count.
    const tinygltf::Accessor& checkedAccessor(int index, const std::string& what) const;

private:
    int componentSize(int type, const std::string& name) const;
    std::pair<const unsigned char*, std::size_t> elements(int viewIndex, std::size_t offset,
                                                          std::size_t count, std::size_t element,
                                                          bool strided,
                                                          const std::string& name) const;
    std::vector<std::uint32_t> integers(int viewIndex, std::size_t offset, std::size_t count,
                                        int type, const std::string& name) const;
    void spend(std::size_t numbers, const std::string& name) const;
    void checkZeros(const tinygltf::Accessor& accessor, const std::string& name) const;

    const tinygltf::Model& model;
    std::string fileName;
    std::size_t budget;
    mutable std::size_t numbersRead = 0;  // against the budget, before each read allocates
    mutable std::size_t bufferBytes = 0;  // of all the model's buffers, once needed
};

}  // namespace umbra
