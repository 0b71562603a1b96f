# Warnings as errors on project code only (third-party headers are included as SYSTEM).
# -ffp-contract=off: no fused multiply-adds, so that the CPU reference evaluates every
# expression exactly as written and the GPU can match it bit for bit where it can.
function(umbra_project_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror -ffp-contract=off)
endfunction()
