// Fuzz target: PNG and JPEG decoding (decodeImage), chosen by the input's signature.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "base/errors.h"
#include "scene/image_decode.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    try {
        (void)umbra::decodeImage(bytes, "fuzz.png");
    } catch (const umbra::InputError&) {
        // a refusal is the decoder's answer to bad input; anything else escaping is a bug
    }
    return 0;
}
