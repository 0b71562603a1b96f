# Warnings as errors on project code only (third-party headers are included as SYSTEM).
# clang (the fuzz preset) also reads the pragmas that silence gcc-only warnings in
# host/scene/tinygltf.h: an unknown warning name there is not an error.
function(umbra_project_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    target_compile_options(${target} PRIVATE -Wno-unknown-warning-option)
  endif()
endfunction()
