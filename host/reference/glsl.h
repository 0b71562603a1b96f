#pragma once
// GLSL-flavoured GLM, so that host/reference reads like shaders/ line by line (DESIGN.md
// "The two implementations of the contract").
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "shaders/layout.h"

namespace umbra::reference {

using glm::ivec2;
using glm::ivec4;
using glm::uvec4;
using glm::vec2;
using glm::vec3;
using glm::vec4;

using glm::clamp;
using glm::cross;
using glm::dot;
using glm::floor;
using glm::length;
using glm::max;
using glm::min;
using glm::normalize;
using glm::abs;
using std::abs;
using std::pow;
using std::sqrt;

using gpu::Light;
using gpu::Material;
using gpu::Plane;
using gpu::SceneUniforms;
using gpu::Sphere;
using gpu::Texture;
using gpu::Triangle;
using gpu::TriangleAttributes;
using gpu::TriangleTangents;

struct Ray {
    vec3 origin;
    vec3 direction;
};

}  // namespace umbra::reference
