# The module graph (README "How it works"): one library per folder of the flow, each
# seeing only the headers of what it links. A module's include root is a folder of the build
# tree holding a link to its own source folder and nothing else, so `#include "cli/..."`
# from host/scene/ is a compile error (no such file), not a convention.
#
#   umbra_expose(TARGET INTERFACE|PUBLIC FOLDER...)  gives TARGET the include root that
#   shows FOLDER (a path below the source root) as its last component, e.g. host/scene as
#   "scene/".
function(umbra_expose target visibility)
  set(root ${PROJECT_BINARY_DIR}/modules/${target})
  file(MAKE_DIRECTORY ${root})
  foreach(folder IN LISTS ARGN)
    get_filename_component(name ${folder} NAME)
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${name} SYMBOLIC)
  endforeach()
  target_include_directories(${target} ${visibility} ${root})
endfunction()

# The floating-point model that parity rests on: no fused multiply-adds, so that the CPU
# reference evaluates every expression exactly as written (and as the shader does, with
# `precise`), and the scene's geometry, the BVH and the 8-bit encoding come out the same
# on every compiler and processor. Given to every module that computes what an image shows,
# and to the tests.
function(umbra_exact_floating_point target)
  target_compile_options(${target} PRIVATE -ffp-contract=off)
endfunction()
