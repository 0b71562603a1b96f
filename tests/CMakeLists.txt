find_package(GTest REQUIRED)
include(GoogleTest)

# DESIGN.md: tests run on Mesa's lavapipe with the validation layer on, and fail (never
# skip) when no device is found.
file(GLOB UMBRA_LAVAPIPE_ICD /usr/share/vulkan/icd.d/lvp_icd.*.json)
if(NOT UMBRA_LAVAPIPE_ICD)
  message(FATAL_ERROR "lavapipe's ICD manifest is missing: run cmake/install-deps.sh")
endif()
set(UMBRA_TEST_ENVIRONMENT
  VK_DRIVER_FILES=${UMBRA_LAVAPIPE_ICD}
  VK_ICD_FILENAMES=${UMBRA_LAVAPIPE_ICD}
  UMBRA_VALIDATION=1)

# Known-answer and unit tests of the core library, one file per host folder.
add_executable(umbra_unit_tests
  unit/test_scene_json.cpp
  unit/test_image.cpp
  unit/test_pack.cpp
  unit/test_intersect.cpp
  unit/test_shade.cpp
  unit/test_raytrace.cpp
  unit/test_shader.cpp)
target_link_libraries(umbra_unit_tests PRIVATE umbra_core GTest::gtest_main)
target_compile_definitions(umbra_unit_tests PRIVATE
  UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
umbra_project_warnings(umbra_unit_tests)
gtest_discover_tests(umbra_unit_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "${UMBRA_TEST_ENVIRONMENT}")

# The CLI as a process: exit codes, the one-line errors, output files.
add_executable(umbra_cli_tests cli/test_cli.cpp)
target_link_libraries(umbra_cli_tests PRIVATE GTest::gtest_main)
target_compile_definitions(umbra_cli_tests PRIVATE
  UMBRA_EXECUTABLE="$<TARGET_FILE:umbra>"
  UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
umbra_project_warnings(umbra_cli_tests)
add_dependencies(umbra_cli_tests umbra)
gtest_discover_tests(umbra_cli_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "${UMBRA_TEST_ENVIRONMENT}")

# GPU against CPU reference: every shipped scene and seeded random scenes (DESIGN.md).
add_executable(umbra_parity_tests
  parity/random_scene.cpp
  parity/test_parity.cpp)
target_include_directories(umbra_parity_tests PRIVATE unit)
target_link_libraries(umbra_parity_tests PRIVATE umbra_core GTest::gtest_main)
target_compile_definitions(umbra_parity_tests PRIVATE
  UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
umbra_project_warnings(umbra_parity_tests)
gtest_discover_tests(umbra_parity_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "${UMBRA_TEST_ENVIRONMENT}")
