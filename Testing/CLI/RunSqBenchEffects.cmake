# Runs sq-bench effects on one small mesh: exit 0, effects.md with a row per effect and method,
# and the opaque box stops rays early (fewer queries per ray than without it, segment query).
# -D SQ_BENCH=<exe> -D INPUT=<mesh> -D OUTPUT_DIR=<dir>
cmake_minimum_required(VERSION 3.16) # lists keep empty elements (CMP0007)
file(REMOVE_RECURSE "${OUTPUT_DIR}")
execute_process(
  COMMAND "${SQ_BENCH}" effects "${INPUT}" --out "${OUTPUT_DIR}" --size 64x64 --frames 1
  RESULT_VARIABLE exit_code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT exit_code EQUAL 0)
  message(FATAL_ERROR "sq-bench effects: exit ${exit_code}\n${out}\n${err}")
endif()
file(STRINGS "${OUTPUT_DIR}/effects.md" lines REGEX "^\\| [^m-]")
list(LENGTH lines count)
# 12 settings by segment query and by the hybrid method, 11 by point query (no exact
# integration), on the one backend that serves here (Embree: no GPU).
if(NOT count EQUAL 35)
  message(FATAL_ERROR "effects.md has ${count} rows, expected 35:\n${out}")
endif()
foreach(line IN LISTS lines)
  string(REPLACE "|" ";" fields "${line}")
  # | mesh | backend | effect | state | method | mapper seconds | frame seconds | queries | ratio |
  list(GET fields 3 effect)
  list(GET fields 5 method)
  list(GET fields 8 queries)
  string(STRIP "${effect}" effect)
  string(STRIP "${method}" method)
  string(STRIP "${queries}" queries)
  if(method STREQUAL "segment" AND effect MATCHES "^none")
    set(none ${queries})
  elseif(method STREQUAL "segment" AND effect MATCHES "depth read$")
    set(depth ${queries})
  endif()
endforeach()
if(NOT depth LESS none)
  message(FATAL_ERROR "the opaque box did not stop rays: ${depth} queries per ray against ${none}\n${out}")
endif()
message(STATUS "${out}")
