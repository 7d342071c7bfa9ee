# Runs sq-bench accuracy on one small mesh and checks what it wrote: a CSV row for each of ours
# (3 methods jittered and the hybrid method without jittering x 2 steps, fixed and adaptive, and
# exact integration by segment query and by the hybrid method) and each of VTK's three
# mappers, finite errors, ours converging towards the reference as the step shrinks, exact
# integration at the reference to float precision, jittering applied, the markdown and the plot.
# -D SQ_BENCH=<exe> -D INPUT=<mesh> -D OUTPUT_DIR=<dir>
cmake_minimum_required(VERSION 3.16) # lists keep empty elements (CMP0007)
file(REMOVE_RECURSE "${OUTPUT_DIR}")
execute_process(
  COMMAND "${SQ_BENCH}" accuracy "${INPUT}" --out "${OUTPUT_DIR}" --size 64x64 --frames 1 --warm-up 0
    --step-factors 1,0.25
  RESULT_VARIABLE exit_code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT exit_code EQUAL 0)
  message(FATAL_ERROR "sq-bench: exit ${exit_code}\n${out}\n${err}")
endif()
get_filename_component(name "${INPUT}" NAME_WE)
foreach(f accuracy.csv accuracy.md accuracy_${name}.png)
  if(NOT EXISTS "${OUTPUT_DIR}/${f}")
    message(FATAL_ERROR "sq-bench did not write ${f}")
  endif()
endforeach()
file(STRINGS "${OUTPUT_DIR}/accuracy.csv" lines)
list(LENGTH lines count)
if(NOT count EQUAL 22) # header + 8 fixed + 8 adaptive + 2 exact of ours + 3 of VTK's
  message(FATAL_ERROR "accuracy.csv has ${count} lines, expected 22:\n${lines}")
endif()
foreach(line IN LISTS lines)
  if(line MATCHES "^mesh,")
    continue()
  endif()
  string(REPLACE "," ";" fields "${line}")
  # mesh,mapper,backend,method,sampling,jitter,step_factor,seconds,rmse,low_pass_rmse,max_abs,
  # psnr_db,rmse_rgba_float,max_abs_rgba_float
  list(GET fields 1 mapper)
  list(GET fields 3 method)
  list(GET fields 4 mode)
  list(GET fields 5 jitter)
  list(GET fields 6 factor)
  list(GET fields 8 rmse)
  list(GET fields 12 rmse_float)
  if(rmse MATCHES "nan|inf" OR rmse GREATER_EQUAL 1)
    message(FATAL_ERROR "not a usable error: ${line}")
  endif()
  if(mapper STREQUAL "ours")
    set(rmse_${method}_${mode}_${jitter}_${factor} ${rmse_float})
    if(mode STREQUAL "exact")
      set(rmse_exact_${method} ${rmse_float})
    endif()
  endif()
endforeach()
foreach(mode fixed adaptive)
  if(NOT rmse_segment_${mode}_on_0.25 LESS rmse_segment_${mode}_on_1)
    message(FATAL_ERROR "ours (${mode}) did not get closer to the reference at the finer step: "
      "${rmse_segment_${mode}_on_1} -> ${rmse_segment_${mode}_on_0.25}")
  endif()
  # Jittering moves the samples: the image, and so its error, is another one.
  if(rmse_hybrid_${mode}_on_1 STREQUAL rmse_hybrid_${mode}_off_1)
    message(FATAL_ERROR "jittering on and off gave the same error (${mode}): ${rmse_hybrid_${mode}_on_1}")
  endif()
endforeach()
# Exact integration against the exact reference: the pre-integration table's error (< 1e-5 for
# pieces of depth below 1, PreIntegration.TableLookupIsWithinItsInterpolationBound) and float;
# 1e-4 leaves a margin of ten.
foreach(method segment hybrid)
  if(NOT rmse_exact_${method} LESS 1e-4)
    message(FATAL_ERROR "exact integration (${method}) is ${rmse_exact_${method}} RMSE from the exact reference")
  endif()
endforeach()
# The hybrid method takes segment query's samples in the same cells, so the same image: the
# same error to the six digits the CSV holds.
foreach(mode fixed adaptive)
  foreach(factor 1 0.25)
    if(NOT rmse_hybrid_${mode}_on_${factor} STREQUAL rmse_segment_${mode}_on_${factor})
      message(FATAL_ERROR "hybrid (${rmse_hybrid_${mode}_on_${factor}}) and segment query "
        "(${rmse_segment_${mode}_on_${factor}}) differ, ${mode} step ${factor}")
    endif()
  endforeach()
endforeach()
message(STATUS "sq-bench accuracy:\n${out}")
