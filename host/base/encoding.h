#pragma once
// How a colour image becomes 8-bit (shading.md §5): a scene's `output.encoding`, read by the
// scene loaders and applied by the image writers. Here, below both, so that neither borrows
// it from the other.

namespace umbra {

enum class Encoding { Linear, Srgb };

}  // namespace umbra
