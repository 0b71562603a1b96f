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

# Known-answer and unit tests of the core library, one file per host folder.
add_executable(umbra_unit_tests
  unit/test_scene_json.cpp
  unit/test_obj.cpp
  unit/test_gltf.cpp
  unit/test_image.cpp
  unit/test_pack.cpp
  unit/test_intersect.cpp
  unit/test_shade.cpp
  unit/test_raytrace.cpp
  unit/test_shader.cpp
  unit/test_validation.cpp
  unit/test_bvh.cpp
  unit/test_texture.cpp
  unit/encode_image.cpp
  unit/test_ray_count.cpp
  unit/test_procedural_mesh.cpp)
target_include_directories(umbra_unit_tests SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(umbra_unit_tests PRIVATE
  umbra_core umbra_test_environment GTest::gtest_main Vulkan::Headers ${CMAKE_DL_LIBS})
target_compile_definitions(umbra_unit_tests PRIVATE
  UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
umbra_project_warnings(umbra_unit_tests)
gtest_discover_tests(umbra_unit_tests DISCOVERY_TIMEOUT 60)

# The CLI as a process: exit codes, the one-line errors, output files.
add_executable(umbra_cli_tests cli/test_cli.cpp)
target_link_libraries(umbra_cli_tests PRIVATE
  umbra_test_environment GTest::gtest_main nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(umbra_cli_tests PRIVATE
  UMBRA_EXECUTABLE="$<TARGET_FILE:umbra>"
  UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
umbra_project_warnings(umbra_cli_tests)
add_dependencies(umbra_cli_tests umbra)
gtest_discover_tests(umbra_cli_tests DISCOVERY_TIMEOUT 60)

# GPU against CPU reference: every shipped scene and seeded random scenes (DESIGN.md).
add_executable(umbra_parity_tests
  parity/random_scene.cpp
  parity/test_parity.cpp)
target_include_directories(umbra_parity_tests PRIVATE unit)
target_link_libraries(umbra_parity_tests PRIVATE
  umbra_core umbra_test_environment GTest::gtest_main nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(umbra_parity_tests PRIVATE
  UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
umbra_project_warnings(umbra_parity_tests)
gtest_discover_tests(umbra_parity_tests DISCOVERY_TIMEOUT 60)
