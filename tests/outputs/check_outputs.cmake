# A study, report and plot on the fixture model fx-abc (outputs alpha_N, beta_ms, gamma,
# delta_J): with its own three objectives, with two chosen in [study] objectives, and the
# misuses of objectives, hv_reference and [plot] colour (exit 2, a message naming the output,
# no folder written). Usage: cmake -DBIN= -DPLUGINS= -DWORK= -DHAVE_PLOT= -P check_outputs.cmake
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(base "[study]\nseed = 3\nprogress = false\n\n[model]\nplugin = fx-abc\n\n[sampler]\nplugin = factorial\nlevels = 3\n\n[surrogate]\nplugin = mlp\nhidden = 8\nmax_epochs = 60\n\n[optimizer]\nplugin = nsga2\npopulation = 24\ngenerations = 12\n\n[active]\nbatch = 5\nmax_iterations = 2\nverify = 6\nsweep_points = 5\n")

function(expect_in text what)
  string(FIND "${text}" "${what}" at)
  if(at LESS 0)
    message(FATAL_ERROR "expected \"${what}\" in:\n${text}")
  endif()
endfunction()
function(expect_not_in text what)
  string(FIND "${text}" "${what}" at)
  if(at GREATER -1)
    message(FATAL_ERROR "did not expect \"${what}\" in:\n${text}")
  endif()
endfunction()

# Runs a study, report and plot; checks the pareto.csv header and the report's tables.
function(study name extra header t3 rows)
  file(WRITE ${WORK}/${name}.ini "${base}${extra}")
  execute_process(COMMAND ${BIN} run --plugin-path ${PLUGINS} -c ${WORK}/${name}.ini -o ${WORK}/${name}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name}: run exited ${rc}:\n${out}\n${err}")
  endif()
  file(STRINGS ${WORK}/${name}/pareto.csv lines LIMIT_COUNT 1)
  if(NOT lines STREQUAL "${header}")
    message(FATAL_ERROR "${name}: pareto.csv header\n  ${lines}\nexpected\n  ${header}")
  endif()
  execute_process(COMMAND ${BIN} report ${WORK}/${name} RESULT_VARIABLE rc OUTPUT_VARIABLE rep ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name}: report exited ${rc}: ${err}")
  endif()
  if(NOT rep MATCHES "${t3}")
    message(FATAL_ERROR "${name}: table 3's header does not match ${t3}:\n${rep}")
  endif()
  foreach(r ${rows})
    if(NOT rep MATCHES "\n  ${r} ")
      message(FATAL_ERROR "${name}: no row '${r}' in:\n${rep}")
    endif()
  endforeach()
  if(NOT rep MATCHES "\n  output +min +max +mean\n")
    message(FATAL_ERROR "${name}: no table 4 header in:\n${rep}")
  endif()
  expect_in("${rep}" "final hypervolume: ")
  expect_not_in("${rep}" "thrust")
  expect_not_in("${rep}" "mW")
  set(REPORT "${rep}" PARENT_SCOPE)
  if(HAVE_PLOT)
    file(REMOVE_RECURSE ${WORK}/${name}/figures)
    execute_process(COMMAND ${BIN} plot --plugin-path ${PLUGINS} ${WORK}/${name} RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${name}: plot exited ${rc}: ${err}")
    endif()
    foreach(f fig4 fig5 fig6 fig7)
      foreach(e png svg)
        if(NOT EXISTS ${WORK}/${name}/figures/${f}.${e})
          message(FATAL_ERROR "${name}: no figures/${f}.${e}")
        endif()
      endforeach()
    endforeach()
    foreach(f fig5 fig6 fig7)  # the PNG's width and height: one panel per objective
      file(READ ${WORK}/${name}/figures/${f}.png hex OFFSET 16 LIMIT 8 HEX)
      set(SIZE_${f} "${hex}" PARENT_SCOPE)
    endforeach()
  endif()
endfunction()

# Three objectives, the model's own flags; gamma is minimised, so its reference is above it.
study(three "hv_reference = 0 0 2\n"
  "p,q,f,A,alpha_N_pred,beta_ms_pred,gamma_pred,alpha_N_sim,beta_ms_sim,gamma_sim,delta_J_sim"
  "  best +p \\[m\\] +q \\[-\\] +f \\[Hz\\] +A \\[deg\\] +alpha \\[N\\] +beta \\[m/s\\] +gamma \\[-\\] +delta \\[J\\]\n"
  "alpha;beta;gamma")
expect_in("${REPORT}" "  delta [J] ")
expect_in("${REPORT}" "hv [100 N*m/s]")
file(READ ${WORK}/three/summary.json js)
expect_in("${js}" "\"hv_unit\": \"100 N*m/s\"")
expect_in("${js}" "\"sense\": \"min\"")
if(HAVE_PLOT)  # fig5 a 2 x 2 matrix of pairwise scatters (1800 x 1440), fig6 and fig7 3 rows of 4 (1600 x 1200)
  if(NOT SIZE_fig5 STREQUAL "00000708000005a0" OR NOT SIZE_fig6 STREQUAL "00000640000004b0"
     OR NOT SIZE_fig7 STREQUAL "00000640000004b0")
    message(FATAL_ERROR "three: figure sizes ${SIZE_fig5} ${SIZE_fig6} ${SIZE_fig7}")
  endif()
endif()

# Two of them chosen; alpha_N and delta_J reported only, in that order.
study(two "hv_reference = 0 2\n\n[plot]\ncolour = alpha_N\n\n[study]\nobjectives = beta_ms:max gamma:min\n"
  "p,q,f,A,beta_ms_pred,gamma_pred,beta_ms_sim,gamma_sim,alpha_N_sim,delta_J_sim"
  "  best +p \\[m\\] +q \\[-\\] +f \\[Hz\\] +A \\[deg\\] +alpha \\[N\\] +beta \\[m/s\\] +gamma \\[-\\] +delta \\[J\\]\n"
  "beta;gamma")
if(REPORT MATCHES "\n  alpha +[0-9]")
  message(FATAL_ERROR "two: alpha is not an objective, yet table 3 has a row for it:\n${REPORT}")
endif()
if(HAVE_PLOT)  # fig5 one scatter (1000 x 720), fig6 and fig7 2 rows of 4 (1600 x 800)
  if(NOT SIZE_fig5 STREQUAL "000003e8000002d0" OR NOT SIZE_fig6 STREQUAL "0000064000000320"
     OR NOT SIZE_fig7 STREQUAL "0000064000000320")
    message(FATAL_ERROR "two: figure sizes ${SIZE_fig5} ${SIZE_fig6} ${SIZE_fig7}")
  endif()
endif()

# Misuse: exit 2, the message, no folder.
function(refused name extra message)
  file(WRITE ${WORK}/${name}.ini "${base}${extra}")
  execute_process(COMMAND ${BIN} run --plugin-path ${PLUGINS} -c ${WORK}/${name}.ini -o ${WORK}/${name}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "${name}: exit ${rc}, expected 2:\n${err}")
  endif()
  string(REPLACE "%INI%" "${WORK}/${name}.ini" message "${message}")
  expect_in("${err}" "${message}")
  if(EXISTS ${WORK}/${name})
    message(FATAL_ERROR "${name}: a refused configuration wrote ${WORK}/${name}")
  endif()
endfunction()
set(offer "(outputs: alpha_N, beta_ms, gamma, delta_J)")
refused(unknown "\n[study]\nobjectives = alpha_N:max zeta:min\n"
  "%INI%:29: [study] objectives = alpha_N:max zeta:min: the model has no output 'zeta' ${offer}")
refused(duplicate "\n[study]\nobjectives = gamma:min gamma:max\n"
  "%INI%:29: [study] objectives = gamma:min gamma:max: output 'gamma' is named twice")
refused(sense "\n[study]\nobjectives = gamma:lowest\n"
  "%INI%:29: [study] objectives = gamma:lowest: 'gamma:lowest': expected OUTPUT:max or OUTPUT:min ${offer}")
refused(empty "\n[study]\nobjectives =\n"
  "%INI%:29: [study] objectives = : an empty list of objectives ${offer}")
refused(reference "hv_reference = 1 2\n"
  "%INI%:27: [active] hv_reference = 1 2: [active] hv_reference: expected 3 values, one per objective")
refused(colour "\n[plot]\ncolour = zeta\n"
  "%INI%:29: [plot] colour = zeta: the model has no output 'zeta' ${offer}")
message(STATUS "fx-abc: 3 and 2 objectives end to end, 6 misuses refused")
