# Runs sq-bench accuracy on one small mesh and checks what it wrote: a CSV row for each of ours
# (2 methods x 2 steps) and each of VTK's three mappers, finite errors, ours converging towards
# the reference as the step shrinks, the markdown and the plot.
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
if(NOT count EQUAL 8) # header + 4 of ours + 3 of VTK's
  message(FATAL_ERROR "accuracy.csv has ${count} lines, expected 8:\n${lines}")
endif()
foreach(line IN LISTS lines)
  if(line MATCHES "^mesh,")
    continue()
  endif()
  string(REPLACE "," ";" fields "${line}")
  list(GET fields 1 mapper)
  list(GET fields 2 method)
  list(GET fields 3 factor)
  list(GET fields 5 rmse)
  if(rmse MATCHES "nan|inf" OR rmse GREATER_EQUAL 1)
    message(FATAL_ERROR "not a usable error: ${line}")
  endif()
  if(mapper STREQUAL "ours")
    set(rmse_${method}_${factor} ${rmse})
  endif()
endforeach()
if(NOT rmse_segment_0.25 LESS rmse_segment_1)
  message(FATAL_ERROR "ours did not get closer to the reference at the finer step: ${rmse_segment_1} -> ${rmse_segment_0.25}")
endif()
message(STATUS "sq-bench accuracy:\n${out}")
