find_package(GTest REQUIRED)
include(GoogleTest)

# Known-answer and unit tests of the core library, one file per host folder.
add_executable(umbra_unit_tests
  unit/test_scene_json.cpp
  unit/test_image.cpp
  unit/test_pack.cpp
  unit/test_intersect.cpp
  unit/test_shade.cpp
  unit/test_raytrace.cpp)
target_link_libraries(umbra_unit_tests PRIVATE umbra_core GTest::gtest_main)
target_compile_definitions(umbra_unit_tests PRIVATE
  UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
umbra_project_warnings(umbra_unit_tests)
gtest_discover_tests(umbra_unit_tests DISCOVERY_TIMEOUT 60)

# The CLI as a process: exit codes, the one-line errors, output files.
add_executable(umbra_cli_tests cli/test_cli.cpp)
target_link_libraries(umbra_cli_tests PRIVATE GTest::gtest_main)
target_compile_definitions(umbra_cli_tests PRIVATE
  UMBRA_EXECUTABLE="$<TARGET_FILE:umbra>"
  UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
umbra_project_warnings(umbra_cli_tests)
add_dependencies(umbra_cli_tests umbra)
gtest_discover_tests(umbra_cli_tests DISCOVERY_TIMEOUT 60)
