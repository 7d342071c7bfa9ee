# Runs sq-render on one input and checks its exit code, and, for a render that must succeed,
# the frame statistics it writes: zero lost rays and zero NaN pixels.
# -D SQ_RENDER=<exe> -D INPUT=<file> -D OUTPUT_DIR=<dir> -D EXPECT_EXIT=<code>
#   [-D TRUNCATE_TO=<bytes>: render a copy of INPUT cut to this many bytes]
#   [-D EXTRA_ARGS=<more sq-render arguments, space-separated>]  [-D EXPECT_MESSAGE=<text the error must contain>]
#   [-D EXPECT_BACKEND=<backend>]  [-D EXPECT_STAT=<key>=<value>: a string the stats must hold]
cmake_minimum_required(VERSION 3.19) # string(JSON)

get_filename_component(name "${INPUT}" NAME)
set(input "${INPUT}")
if(DEFINED TRUNCATE_TO)
  set(input "${OUTPUT_DIR}/truncated_${name}")
  execute_process(COMMAND head -c ${TRUNCATE_TO} "${INPUT}" OUTPUT_FILE "${input}")
endif()

separate_arguments(extra_args UNIX_COMMAND "${EXTRA_ARGS}")
set(stats "${OUTPUT_DIR}/${name}.json")
file(REMOVE "${stats}")
execute_process(
  COMMAND "${SQ_RENDER}" "${input}" --size 96x96 --frames 1
    --out "${OUTPUT_DIR}/${name}.png" --stats "${stats}" ${extra_args}
  RESULT_VARIABLE exit_code OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "sq-render ${name}: exit ${exit_code}\n${err}")

if(NOT exit_code STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "sq-render ${name}: exit code ${exit_code}, expected ${EXPECT_EXIT}\n${out}\n${err}")
endif()
if(DEFINED EXPECT_MESSAGE AND NOT err MATCHES "${EXPECT_MESSAGE}")
  message(FATAL_ERROR "sq-render ${name}: the error does not say '${EXPECT_MESSAGE}':\n${err}")
endif()
if(EXPECT_EXIT EQUAL 0)
  file(READ "${stats}" json)
  foreach(key lost_rays nan_pixels)
    string(JSON value GET "${json}" ${key})
    if(NOT value EQUAL 0)
      message(FATAL_ERROR "sq-render ${name}: ${key} = ${value}\n${json}")
    endif()
  endforeach()
  if(DEFINED EXPECT_BACKEND)
    string(JSON backend GET "${json}" backend)
    if(NOT backend STREQUAL "${EXPECT_BACKEND}")
      message(FATAL_ERROR "sq-render ${name}: backend ${backend}, expected ${EXPECT_BACKEND}")
    endif()
  endif()
  if(DEFINED EXPECT_STAT)
    string(REPLACE "=" ";" pair "${EXPECT_STAT}")
    list(GET pair 0 key)
    list(GET pair 1 expected)
    string(JSON value GET "${json}" ${key})
    if(NOT value STREQUAL "${expected}")
      message(FATAL_ERROR "sq-render ${name}: ${key} is '${value}', expected '${expected}'\n${json}")
    endif()
  endif()
  string(JSON rays GET "${json}" rays)
  if(rays EQUAL 0)
    message(FATAL_ERROR "sq-render ${name}: no rays traced\n${json}")
  endif()
endif()
