# Micro-benchmarks of the BVH build and CPU traversal (Google Benchmark, Debian's
# libbenchmark-dev): `cmake --preset bench && cmake --build build/bench`, then
# build/bench/tests/bench/umbra_micro_bench.
find_package(benchmark REQUIRED)
add_executable(umbra_micro_bench micro_bench.cpp)
target_link_libraries(umbra_micro_bench PRIVATE umbra_reference benchmark::benchmark)
umbra_project_warnings(umbra_micro_bench)

# A smoke run for `ctest --preset bench`: every benchmark once, on the smallest mesh; the
# figures mean nothing at this length.
add_test(NAME MicroBench.Smoke
  COMMAND umbra_micro_bench "--benchmark_filter=triangles:10000(/|$)"
          --benchmark_min_time=0.001)

# The Embree comparison (README "Embree comparison"): Embree 3's queries on the rays that
# `umbra bench` casts, on the same packed scene. Only here, and only where Debian's
# libembree-dev is installed: umbra itself never depends on Embree.
find_package(embree 3 QUIET)
if(embree_FOUND)
  add_executable(umbra_embree_bench embree_bench.cpp)
  target_link_libraries(umbra_embree_bench
    PRIVATE umbra_reference embree CLI11::CLI11 nlohmann_json::nlohmann_json)
  umbra_project_warnings(umbra_embree_bench)

  set(embree_smoke_scene ${PROJECT_SOURCE_DIR}/scenes/bench/spheres.json)
  add_test(NAME EmbreeBench.Smoke
    COMMAND umbra_embree_bench ${embree_smoke_scene} --frames 1 --warmup 0 --packets)
  # The same rays as umbra's CPU reference casts: both programs' counts of one frame.
  add_test(NAME EmbreeBench.CastsTheRaysOfUmbraBench
    COMMAND ${CMAKE_COMMAND}
            -DUMBRA=$<TARGET_FILE:umbra>
            -DEMBREE_BENCH=$<TARGET_FILE:umbra_embree_bench>
            -DSCENE=${embree_smoke_scene}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/same_ray_count.cmake)
else()
  message(STATUS "Embree 3 not found (Debian: libembree-dev): umbra_embree_bench is skipped")
endif()
