#pragma once
// glTF 2.0 primitives (§3.7.2.1) as umbra triangles.
#include <string>
#include <vector>

#include "scene/gltf_accessors.h"
#include "scene/scene.h"
#include "scene/tinygltf.h"

namespace umbra {

// Appends to `triangles` those of `primitive`, whose `mode` is TRIANGLES, TRIANGLE_STRIP or
// TRIANGLE_FAN, each of `material`; none when it has no POSITION. Every attribute and index
// is checked against the others; `name` ("mesh 2 primitive 0") names it in messages.
void appendTriangles(const tinygltf::Model& model, const AccessorReader& reader,
                     const tinygltf::Primitive& primitive, int mode, int material,
                     const std::string& name, std::vector<Triangle>& triangles);

}  // namespace umbra
