# Warnings as errors on project code only (third-party headers are included as SYSTEM).
function(umbra_project_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endfunction()
