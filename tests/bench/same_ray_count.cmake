# ctest EmbreeBench.CastsTheRaysOfUmbraBench: one frame of SCENE with `umbra bench
# --backend cpu` and with umbra_embree_bench (both modes); their rays per frame must agree.
# cmake -DUMBRA=... -DEMBREE_BENCH=... -DSCENE=... -P same_ray_count.cmake
#
# They may differ by one ray in RAYS_PER_ALLOWED_DIFFERENCE: Embree's sphere and triangle tests
# are not umbra's formulas, so a ray that grazes a silhouette may hit in one and miss in the
# other, and a hit point a float apart may see a light's L · N > 0 the other way (the same
# allowance as between umbra's own backends, README "Benchmarks").
set(RAYS_PER_ALLOWED_DIFFERENCE 10000)

foreach(variable UMBRA EMBREE_BENCH SCENE)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "same_ray_count.cmake: -D${variable}=... is missing")
  endif()
endforeach()

function(run_json output_variable)
  execute_process(COMMAND ${ARGN}
    OUTPUT_VARIABLE output ERROR_VARIABLE errors RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${ARGN}: exit ${status}: ${errors}")
  endif()
  set(${output_variable} "${output}" PARENT_SCOPE)
endfunction()

run_json(umbra_json ${UMBRA} bench ${SCENE} --backend cpu --frames 1 --warmup 0 --json -q)
run_json(embree_json ${EMBREE_BENCH} ${SCENE} --frames 1 --warmup 0 --packets --json)
string(JSON umbra_rays GET "${umbra_json}" variants 0 rays)

foreach(mode single packet8)
  string(JSON embree_rays GET "${embree_json}" ${mode} rays)
  math(EXPR difference "${embree_rays} - ${umbra_rays}")
  if(difference LESS 0)
    math(EXPR difference "-(${difference})")
  endif()
  # math() is integer only: difference / rays <= 1 / N as difference * N <= rays.
  math(EXPR scaled "${difference} * ${RAYS_PER_ALLOWED_DIFFERENCE}")
  message(STATUS "${mode}: Embree ${embree_rays} rays, umbra ${umbra_rays} (differ by ${difference})")
  if(scaled GREATER umbra_rays)
    message(FATAL_ERROR
      "${mode}: Embree cast ${embree_rays} rays, umbra bench ${umbra_rays}: more than "
      "one ray in ${RAYS_PER_ALLOWED_DIFFERENCE} apart")
  endif()
endforeach()
