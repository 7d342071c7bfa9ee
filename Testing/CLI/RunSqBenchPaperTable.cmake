# Runs sq-bench paper-table on one small mesh with two minimum steps: exit 0, paper_table.md
# with a block per centring and backend, each with a row per minimum step and the highest
# speed-up; positive frame rates; segment query at the finer step makes fewer queries per ray
# than point query (one per cell crossed against one per sample); the Figure 3 images.
# -D SQ_BENCH=<exe> -D INPUT=<mesh> -D OUTPUT_DIR=<dir> -D BACKENDS=<list>
cmake_minimum_required(VERSION 3.16)
file(REMOVE_RECURSE "${OUTPUT_DIR}")
string(REPLACE ";" "," backends "${BACKENDS}")
execute_process(
  COMMAND "${SQ_BENCH}" paper-table "${INPUT}" --out "${OUTPUT_DIR}" --size 48x48 --frames 1 --warm-up 0
    --min-steps 0.05,1 --backends ${backends}
  RESULT_VARIABLE exit_code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT exit_code EQUAL 0)
  message(FATAL_ERROR "sq-bench paper-table: exit ${exit_code}\n${out}\n${err}")
endif()
get_filename_component(name "${INPUT}" NAME_WE)
foreach(backend IN LISTS BACKENDS)
  foreach(image render segment_queries point_queries)
    if(NOT EXISTS "${OUTPUT_DIR}/figure3_${name}_${backend}_${image}.png")
      message(FATAL_ERROR "no figure3_${name}_${backend}_${image}.png")
    endif()
  endforeach()
endforeach()
file(STRINGS "${OUTPUT_DIR}/paper_table.md" rows REGEX "^\\| [0-9]")
file(STRINGS "${OUTPUT_DIR}/paper_table.md" best REGEX "^\\| highest speed-up")
list(LENGTH BACKENDS backend_count)
math(EXPR expected_rows "2 * 2 * ${backend_count}") # 2 steps x 2 centrings x backends
list(LENGTH rows row_count)
list(LENGTH best best_count)
math(EXPR expected_best "2 * ${backend_count}")
if(NOT row_count EQUAL expected_rows OR NOT best_count EQUAL expected_best)
  message(FATAL_ERROR "paper_table.md has ${row_count} step rows and ${best_count} speed-up rows, "
    "expected ${expected_rows} and ${expected_best}:\n${out}")
endif()
foreach(row IN LISTS rows)
  string(REPLACE "|" ";" fields "${row}")
  list(GET fields 1 step)
  list(GET fields 2 fps_segment)
  list(GET fields 3 fps_point)
  list(GET fields 5 queries_segment)
  list(GET fields 6 queries_point)
  if(NOT fps_segment GREATER 0 OR NOT fps_point GREATER 0)
    message(FATAL_ERROR "a frame rate is not positive: ${row}")
  endif()
  string(STRIP "${step}" step)
  if(step STREQUAL "0.05" AND NOT queries_segment LESS queries_point)
    message(FATAL_ERROR "segment query made no fewer queries than point query at step 0.05: ${row}")
  endif()
endforeach()
message(STATUS "${out}")
