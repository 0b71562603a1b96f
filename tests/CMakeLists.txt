find_package(GTest REQUIRED)
include(GoogleTest)

# DESIGN.md: tests run on Mesa's lavapipe with the validation layer on, and fail (never
# skip) when no device is found.
set(UMBRA_LAVAPIPE_ICD /usr/share/vulkan/icd.d/lvp_icd.${CMAKE_SYSTEM_PROCESSOR}.json)
if(NOT EXISTS ${UMBRA_LAVAPIPE_ICD})
  message(FATAL_ERROR "lavapipe's ICD manifest is missing: run cmake/install-deps.sh")
endif()
# Every test executable sets the environment it needs itself (test_environment.cpp).
add_library(umbra_test_environment OBJECT test_environment.cpp)
target_compile_definitions(umbra_test_environment PRIVATE
  UMBRA_LAVAPIPE_ICD="${UMBRA_LAVAPIPE_ICD}")
umbra_project_warnings(umbra_test_environment)

# tests/support: the fixture that runs one body on both backends, and the scene builders.
add_library(umbra_test_support INTERFACE)
target_include_directories(umbra_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(umbra_test_support INTERFACE
  umbra_reference umbra_vulkan GTest::gtest_main)

# The whole suite shares one start-up cache (README "Start-up cache") in the build tree:
# never the user's ~/.cache, and a rerun (or CI with the build folder kept) starts warm.
# Tests of the cache itself set UMBRA_CACHE_DIR to a folder of their own.
set(UMBRA_TEST_CACHE_DIR ${CMAKE_BINARY_DIR}/test-cache)
target_compile_definitions(umbra_test_environment PRIVATE
  UMBRA_TEST_CACHE_DIR="${UMBRA_TEST_CACHE_DIR}")

# Every test executable: the project's warnings and the floating-point model of the
# reference (cmake/modules.cmake), since tests compute known answers in float by hand.
function(umbra_test_target target)
  umbra_project_warnings(${target})
  umbra_exact_floating_point(${target})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "UMBRA_CACHE_DIR=${UMBRA_TEST_CACHE_DIR}")
endfunction()

# Known-answer and unit tests of the core library, one file per host folder.
add_executable(umbra_unit_tests
  unit/test_scene_json.cpp
  unit/test_obj.cpp
  unit/test_gltf.cpp
  unit/test_gltf_materials.cpp
  unit/test_gltf_accessors.cpp
  unit/test_gltf_pose.cpp
  unit/test_scene_files.cpp
  unit/test_image.cpp
  unit/test_pack.cpp
  unit/test_intersect.cpp
  unit/test_shade.cpp
  unit/test_raytrace.cpp
  unit/test_secondary_rays.cpp
  unit/test_coverage.cpp
  unit/test_shader.cpp
  unit/test_mirror.cpp
  unit/test_validation.cpp
  unit/test_bvh.cpp
  unit/test_texture.cpp
  unit/test_material_maps.cpp
  unit/encode_image.cpp
  unit/test_ray_count.cpp
  unit/test_backend.cpp
  unit/test_cache.cpp
  unit/test_procedural_mesh.cpp
  unit/test_regions.cpp)
# stb: a second PNG decoder, not umbra's, to read what umbra writes, and test inputs' encoder.
find_path(STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED)
target_include_directories(umbra_unit_tests SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(umbra_unit_tests PRIVATE
  umbra_test_support umbra_regions umbra_test_environment Vulkan::Headers ${CMAKE_DL_LIBS})
target_compile_definitions(umbra_unit_tests PRIVATE
  UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
umbra_test_target(umbra_unit_tests)

# The CLI as a process: exit codes, the one-line errors, output files; and the flags that
# the commands share (umbra_cli), tested directly.
add_executable(umbra_cli_tests cli/test_cli.cpp cli/test_faults.cpp cli/test_regions.cpp)
# GCC 12 at -O1 with the sanitizers (the asan preset) warns of a maybe-uninitialized member
# inside libstdc++'s own std::regex, which test_cli.cpp uses to read the CLI's text back.
set_source_files_properties(cli/test_cli.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
target_link_libraries(umbra_cli_tests PRIVATE
  umbra_cli umbra_test_environment GTest::gtest_main nlohmann_json::nlohmann_json
  ${CMAKE_DL_LIBS})
target_compile_definitions(umbra_cli_tests PRIVATE
  UMBRA_EXECUTABLE="$<TARGET_FILE:umbra>"
  UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(umbra_cli_tests umbra)
umbra_test_target(umbra_cli_tests)

# GPU against CPU reference: every shipped scene and seeded random scenes (DESIGN.md), and
# what those random scenes cover.
add_executable(umbra_parity_tests
  parity/random_scene.cpp
  parity/ray_trees.cpp
  parity/test_random_scene.cpp
  parity/test_parity.cpp)
target_link_libraries(umbra_parity_tests PRIVATE
  umbra_test_support umbra_test_environment nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(umbra_parity_tests PRIVATE
  UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
umbra_test_target(umbra_parity_tests)

# The fuzz targets replayed on their regression inputs and seeds (tests/fuzz).
add_subdirectory(fuzz)
