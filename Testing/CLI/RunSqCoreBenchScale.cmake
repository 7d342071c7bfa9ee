# Runs sq-core-bench --scale on a generated tetrahedral mesh (about 100k cells): exit 0, one row,
# and the memory it reports within the budget Bench/RESULTS.md ("Scale") documents.
# -D SQ_CORE_BENCH=<exe>
cmake_minimum_required(VERSION 3.16) # lists keep empty elements (CMP0007)
execute_process(
  COMMAND "${SQ_CORE_BENCH}" --scale generate:tet:100000 --size 32x32 --frames 1 --warm-up 0 --backends embree
  RESULT_VARIABLE exit_code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT exit_code EQUAL 0)
  message(FATAL_ERROR "sq-core-bench --scale: exit ${exit_code}\n${out}\n${err}")
endif()
string(REGEX MATCH "\\| generate:tet:100000 \\|[^\n]*" row "${out}")
if(row STREQUAL "")
  message(FATAL_ERROR "no row for generate:tet:100000:\n${out}")
endif()
string(REPLACE "|" ";" fields "${row}")
list(GET fields 2 cells)
list(GET fields 7 faceSetBytes)
list(GET fields 8 structureBytes)
list(GET fields 12 frameSeconds)
foreach(v cells faceSetBytes structureBytes frameSeconds)
  string(STRIP "${${v}}" ${v})
endforeach()
# The face set of a tetrahedral mesh: per face 8 bytes (Face) and per triangle 12 (indices; the
# face's triangle range and the triangle-to-face map are the identity there, not stored), about
# 2.03 of each per cell, plus 4 cell faces of 4 bytes (no offsets: every cell a tetrahedron) and
# 2 flag bytes: 20 x 2.03 + 18 = 58.6 bytes per cell (a small mesh has more boundary faces: up to
# 2.1, 60). Above 64 an array grew; below 55 one is not counted.
if(faceSetBytes LESS 55 OR faceSetBytes GREATER 64)
  message(FATAL_ERROR "face set ${faceSetBytes} bytes per cell, expected 55 to 64\n${out}")
endif()
# Embree's compact BVH: 57 to 64 bytes per cell measured from 100k to 50M cells; above 80 the
# compact layout is not in use, below 30 the memory monitor missed the build.
if(structureBytes LESS 30 OR structureBytes GREATER 80)
  message(FATAL_ERROR "BVH ${structureBytes} bytes per cell, expected 30 to 80\n${out}")
endif()
if(NOT cells GREATER 90000 OR NOT frameSeconds GREATER 0)
  message(FATAL_ERROR "implausible row: ${cells} cells, frame ${frameSeconds} s\n${out}")
endif()
message(STATUS "${row}")
