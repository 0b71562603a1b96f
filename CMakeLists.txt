cmake_minimum_required(VERSION 3.25)
project(umbra VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(cmake/warnings.cmake)
include(cmake/embed.cmake)

find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(glm REQUIRED)
find_package(Threads REQUIRED)
find_package(glslang REQUIRED CONFIG)
find_package(VulkanHeaders REQUIRED CONFIG)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_path(STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED)

# Text that ships inside the binary, so that umbra works from any folder.
set(UMBRA_SHADERS
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/layout.h
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/camera.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/intersect.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/bvh.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/texture.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/shade.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/raytrace.comp)
umbra_embed_files(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded/default_scene.cpp
  FUNCTION defaultSceneFiles
  FILES ${CMAKE_CURRENT_SOURCE_DIR}/scenes/default.json)
umbra_embed_files(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded/shaders.cpp
  FUNCTION shaderFiles
  FILES ${UMBRA_SHADERS})

add_library(umbra_core STATIC
  host/scene/scene.cpp
  host/scene/scene_json.cpp
  host/scene/mesh.cpp
  host/scene/obj.cpp
  host/scene/gltf.cpp
  host/scene/image_decode.cpp
  host/scene/framing.cpp
  host/scene/procedural_mesh.cpp
  host/pack/pack.cpp
  host/bvh/bvh.cpp
  host/reference/bvh.cpp
  host/reference/camera.cpp
  host/reference/intersect.cpp
  host/reference/shade.cpp
  host/reference/texture.cpp
  host/reference/raytrace.cpp
  host/image/image.cpp
  host/image/write.cpp
  host/image/agreement.cpp
  host/vulkan/context.cpp
  host/vulkan/shader_compiler.cpp
  host/vulkan/vulkan_renderer.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded/default_scene.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded/shaders.cpp)
target_include_directories(umbra_core PUBLIC host ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(umbra_core SYSTEM PRIVATE ${STB_INCLUDE_DIR})
# The Vulkan loader is opened at run time (vk::raii::Context), never linked: without one,
# umbra still starts and says so.
target_link_libraries(umbra_core
  PUBLIC glm::glm Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json Vulkan::Headers ${CMAKE_DL_LIBS}
          glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
          PNG::PNG JPEG::JPEG)
target_compile_definitions(umbra_core PUBLIC UMBRA_VERSION="${PROJECT_VERSION}")
umbra_project_warnings(umbra_core)

add_executable(umbra
  host/cli/main.cpp
  host/cli/common.cpp
  host/cli/progress.cpp
  host/cli/render_command.cpp
  host/cli/compare_command.cpp
  host/cli/devices_command.cpp
  host/cli/bench_command.cpp)
target_link_libraries(umbra PRIVATE umbra_core CLI11::CLI11 nlohmann_json::nlohmann_json)
umbra_project_warnings(umbra)

# The meshes of scenes/bench/ (README "Benchmarks"), generated rather than committed:
# `cmake --build build/default --target bench-meshes` writes them into the source tree.
add_executable(umbra_bench_meshes tools/bench_meshes.cpp)
target_link_libraries(umbra_bench_meshes PRIVATE umbra_core)
umbra_project_warnings(umbra_bench_meshes)
add_custom_target(bench-meshes
  COMMAND umbra_bench_meshes ${CMAKE_CURRENT_SOURCE_DIR}/scenes/bench/meshes
  COMMENT "Writing the generated meshes of scenes/bench/"
  VERBATIM)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# Google Benchmark micro-benchmarks (README "Benchmarks"): the `bench` preset turns them on.
option(UMBRA_BENCHMARKS "Build the Google Benchmark micro-benchmarks (tests/bench)" OFF)
if(UMBRA_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests/bench)
endif()
