# Micro-benchmarks of the BVH build and CPU traversal (Google Benchmark, Debian's
# libbenchmark-dev): `cmake --preset bench && cmake --build build/bench`, then
# build/bench/tests/bench/umbra_micro_bench.
find_package(benchmark REQUIRED)
add_executable(umbra_micro_bench micro_bench.cpp)
target_link_libraries(umbra_micro_bench PRIVATE umbra_core benchmark::benchmark)
umbra_project_warnings(umbra_micro_bench)

# A smoke run for `ctest --preset bench`: every benchmark once, on the smallest mesh; the
# figures mean nothing at this length.
add_test(NAME MicroBench.Smoke
  COMMAND umbra_micro_bench "--benchmark_filter=triangles:10000(/|$)"
          --benchmark_min_time=0.001)
