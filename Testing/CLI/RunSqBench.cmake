# Runs sq-bench accuracy on one small mesh and checks what it wrote: a CSV row for each of ours
# (2 methods x 2 steps, fixed and adaptive, and exact integration) and each of VTK's three
# mappers, finite errors, ours converging towards the reference as the step shrinks, exact
# integration at the reference to float precision, the markdown and the plot.
# -D SQ_BENCH=<exe> -D INPUT=<mesh> -D OUTPUT_DIR=<dir>
cmake_minimum_required(VERSION 3.16) # lists keep empty elements (CMP0007)
file(REMOVE_RECURSE "${OUTPUT_DIR}")
execute_process(
  COMMAND "${SQ_BENCH}" accuracy "${INPUT}" --out "${OUTPUT_DIR}" --size 64x64 --frames 1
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
if(NOT count EQUAL 13) # header + 4 fixed + 4 adaptive + 1 exact of ours + 3 of VTK's
  message(FATAL_ERROR "accuracy.csv has ${count} lines, expected 13:\n${lines}")
endif()
foreach(line IN LISTS lines)
  if(line MATCHES "^mesh,")
    continue()
  endif()
  string(REPLACE "," ";" fields "${line}")
  list(GET fields 1 mapper)
  list(GET fields 2 method)
  list(GET fields 3 mode)
  list(GET fields 4 factor)
  list(GET fields 6 rmse)
  list(GET fields 9 rmse_float)
  if(rmse MATCHES "nan|inf" OR rmse GREATER_EQUAL 1)
    message(FATAL_ERROR "not a usable error: ${line}")
  endif()
  if(mapper STREQUAL "ours")
    set(rmse_${method}_${mode}_${factor} ${rmse_float})
    if(mode STREQUAL "exact")
      set(rmse_exact ${rmse_float})
    endif()
  endif()
endforeach()
foreach(mode fixed adaptive)
  if(NOT rmse_segment_${mode}_0.25 LESS rmse_segment_${mode}_1)
    message(FATAL_ERROR "ours (${mode}) did not get closer to the reference at the finer step: "
      "${rmse_segment_${mode}_1} -> ${rmse_segment_${mode}_0.25}")
  endif()
endforeach()
# Exact integration against the exact reference: the pre-integration table's error (< 1e-5 for
# pieces of depth below 1, PreIntegration.TableLookupIsWithinItsInterpolationBound) and float;
# 1e-4 leaves a margin of ten.
if(NOT rmse_exact LESS 1e-4)
  message(FATAL_ERROR "exact integration is ${rmse_exact} RMSE from the exact reference")
endif()
message(STATUS "sq-bench accuracy:\n${out}")
