# The fuzz targets (README "Fuzzing"), one source each defining LLVMFuzzerTestOneInput.
# With UMBRA_FUZZ (the `fuzz` preset, clang): libFuzzer executables fuzz_<name>, run by
# tests/fuzz/run.sh. In the normal suite (gcc, default and asan presets): each source with
# replay_main.cpp, a ctest test Fuzz.<name> that feeds it every file of regressions/<name>/
# (every input that ever failed) and of corpus/<name>/ (the seeds).
set(UMBRA_FUZZ_TARGETS scene_json gltf obj image)

add_library(umbra_fuzz_files STATIC fuzz_files.cpp)
target_include_directories(umbra_fuzz_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
umbra_project_warnings(umbra_fuzz_files)

foreach(name IN LISTS UMBRA_FUZZ_TARGETS)
  if(UMBRA_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} fuzz_${name}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target umbra_fuzz_replay_${name})
    add_executable(${target} fuzz_${name}.cpp replay_main.cpp)
    add_test(NAME Fuzz.${name}
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endif()
  target_link_libraries(${target} PRIVATE umbra_pack umbra_fuzz_files)
  umbra_project_warnings(${target})
  umbra_exact_floating_point(${target})
endforeach()
