cmake_minimum_required(VERSION 3.25)
project(umbra VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The `fuzz` preset (README "Fuzzing"): only the loaders, pack and the BVH, built with clang's
# libFuzzer and sanitizers, and the fuzz targets of tests/fuzz; no Vulkan, CLI or test suite.
option(UMBRA_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang)" OFF)

include(cmake/warnings.cmake)
include(cmake/embed.cmake)
include(cmake/modules.cmake)

find_package(nlohmann_json 3.10 REQUIRED)
find_package(glm REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
if(NOT UMBRA_FUZZ)
  find_package(CLI11 2.1 REQUIRED)
  find_package(glslang REQUIRED CONFIG)
  find_package(VulkanHeaders REQUIRED CONFIG)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
endif()

# Text that ships inside the binary, so that umbra works from any folder: the default scene
# (in umbra_scene) and every file of shaders/ (in umbra_vulkan), listed from the folder.
file(GLOB UMBRA_SHADERS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.h)
umbra_embed_files(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded/default_scene.cpp
  FUNCTION defaultSceneFiles
  FILES ${CMAKE_CURRENT_SOURCE_DIR}/scenes/default.json)
if(NOT UMBRA_FUZZ)
umbra_embed_files(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded/shaders.cpp
  FUNCTION shaderFiles
  FILES ${UMBRA_SHADERS})

# The modules, upstream first (cmake/modules.cmake). Each links only what is upstream of
# it, and sees only the headers of what it links.

endif()

# host/base: the error types of the exit codes, the interruption flag, the output encoding,
# the embedded files' declarations, and the test-only fault injection (test_faults.h), which
# is compiled in only where the test suite is built.
include(CTest)
option(UMBRA_TEST_HOOKS "Compile in the test-only fault injection (UMBRA_TEST_FAULT)"
       ${BUILD_TESTING})
add_library(umbra_base INTERFACE)
umbra_expose(umbra_base INTERFACE host/base)
if(UMBRA_TEST_HOOKS)
  target_compile_definitions(umbra_base INTERFACE UMBRA_TEST_HOOKS)
endif()

# shaders/layout.h: the GPU data layout, for C++ and GLSL.
add_library(umbra_layout INTERFACE)
umbra_expose(umbra_layout INTERFACE shaders)
target_link_libraries(umbra_layout INTERFACE glm::glm)

if(NOT UMBRA_FUZZ)
# host/image: the float image, its 8-bit encodings and writers, the agreement figures.
add_library(umbra_image STATIC
  host/image/image.cpp
  host/image/write.cpp
  host/image/agreement.cpp)
umbra_expose(umbra_image PUBLIC host/image)
target_link_libraries(umbra_image PUBLIC umbra_base glm::glm PRIVATE PNG::PNG)
endif()

# host/scene: the scene model and its loaders.
add_library(umbra_scene STATIC
  host/scene/scene.cpp
  host/scene/scene_json.cpp
  host/scene/mesh.cpp
  host/scene/obj.cpp
  host/scene/gltf.cpp
  host/scene/gltf_accessors.cpp
  host/scene/gltf_primitives.cpp
  host/scene/gltf_skin.cpp
  host/scene/gltf_animation.cpp
  host/scene/gltf_materials.cpp
  host/scene/gltf_scene.cpp
  host/scene/scene_files.cpp
  host/scene/image_decode.cpp
  host/scene/framing.cpp
  host/scene/procedural_mesh.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded/default_scene.cpp)
umbra_expose(umbra_scene PUBLIC host/scene)
target_link_libraries(umbra_scene
  PUBLIC umbra_base glm::glm
  PRIVATE nlohmann_json::nlohmann_json PNG::PNG JPEG::JPEG)

# host/pack + host/bvh: the flat GPU-layout arrays and the BVH they are ordered by.
add_library(umbra_pack STATIC
  host/pack/pack.cpp
  host/bvh/bvh.cpp)
umbra_expose(umbra_pack PUBLIC host/pack host/bvh)
target_link_libraries(umbra_pack PUBLIC umbra_scene umbra_layout Threads::Threads)

if(UMBRA_FUZZ)
  foreach(module umbra_scene umbra_pack)
    umbra_project_warnings(${module})
    umbra_exact_floating_point(${module})
  endforeach()
  add_subdirectory(tests/fuzz)
  return()
endif()

# host/backend: what every backend is asked and what it reports (the Backend interface).
add_library(umbra_backend STATIC
  host/backend/backend.cpp)
umbra_expose(umbra_backend PUBLIC host/backend)
target_link_libraries(umbra_backend PUBLIC umbra_pack umbra_image)

# host/reference: the CPU reference backend.
add_library(umbra_reference STATIC
  host/reference/bvh.cpp
  host/reference/camera.cpp
  host/reference/intersect.cpp
  host/reference/material.cpp
  host/reference/shade.cpp
  host/reference/texture.cpp
  host/reference/raytrace.cpp)
umbra_expose(umbra_reference PUBLIC host/reference)
target_link_libraries(umbra_reference PUBLIC umbra_backend Threads::Threads)

# host/cache: umbra's cache folder on disk, its entries and their atomic stores.
add_library(umbra_cache STATIC
  host/cache/disk_cache.cpp)
umbra_expose(umbra_cache PUBLIC host/cache)
target_link_libraries(umbra_cache PRIVATE PkgConfig::XXHASH)

# host/vulkan + shaders/: the Vulkan compute backend. The Vulkan loader is opened at run
# time (vk::raii::Context), never linked: without one, umbra still starts and says so.
add_library(umbra_vulkan STATIC
  host/vulkan/context.cpp
  host/vulkan/shader_compiler.cpp
  host/vulkan/shader_cache.cpp
  host/vulkan/pipeline_cache.cpp
  host/vulkan/vulkan_renderer.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded/shaders.cpp)
umbra_expose(umbra_vulkan PUBLIC host/vulkan)
target_link_libraries(umbra_vulkan
  PUBLIC umbra_backend umbra_cache
  PRIVATE Vulkan::Headers ${CMAKE_DL_LIBS}
          glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits)

# host/regions: a render split into regions and put back together (parts, their sidecars,
# the plan of a job array).
add_library(umbra_regions STATIC
  host/regions/part.cpp
  host/regions/assemble.cpp
  host/regions/plan.cpp)
umbra_expose(umbra_regions PUBLIC host/regions)
target_link_libraries(umbra_regions
  PUBLIC umbra_reference
  PRIVATE umbra_cache nlohmann_json::nlohmann_json)

# host/cli: the sub-commands; main.cpp is the executable.
add_library(umbra_cli STATIC
  host/cli/common.cpp
  host/cli/progress.cpp
  host/cli/render_command.cpp
  host/cli/compare_command.cpp
  host/cli/devices_command.cpp
  host/cli/bench_command.cpp
  host/cli/bench_report.cpp
  host/cli/plan_command.cpp
  host/cli/assemble_command.cpp)
umbra_expose(umbra_cli PUBLIC host/cli)
target_link_libraries(umbra_cli
  PUBLIC umbra_reference umbra_vulkan umbra_regions CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(umbra_cli PRIVATE UMBRA_VERSION="${PROJECT_VERSION}")

add_executable(umbra host/cli/main.cpp)
target_link_libraries(umbra PRIVATE umbra_cli)
target_compile_definitions(umbra PRIVATE UMBRA_VERSION="${PROJECT_VERSION}")

foreach(module umbra_image umbra_scene umbra_pack umbra_backend umbra_reference umbra_cache
               umbra_vulkan umbra_regions umbra_cli umbra)
  umbra_project_warnings(${module})
endforeach()
foreach(module umbra_image umbra_scene umbra_pack umbra_reference)
  umbra_exact_floating_point(${module})
endforeach()

# The meshes of scenes/bench/ (README "Benchmarks"), generated rather than committed:
# `cmake --build build/default --target bench-meshes` writes them into the source tree.
add_executable(umbra_bench_meshes tools/bench_meshes.cpp)
target_link_libraries(umbra_bench_meshes PRIVATE umbra_scene)
umbra_project_warnings(umbra_bench_meshes)
add_custom_target(bench-meshes
  COMMAND umbra_bench_meshes ${CMAKE_CURRENT_SOURCE_DIR}/scenes/bench/meshes
  COMMENT "Writing the generated meshes of scenes/bench/"
  VERBATIM)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# Google Benchmark micro-benchmarks (README "Benchmarks"): the `bench` preset turns them on.
option(UMBRA_BENCHMARKS "Build the Google Benchmark micro-benchmarks (tests/bench)" OFF)
if(UMBRA_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests/bench)
endif()
