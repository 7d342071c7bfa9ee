# consumer.find_package: installs this build into BINARY/consumer/install, configures and builds
# Testing/Consumer there as a separate project (find_package(VTK), find_package(
# SegmentQueryVolumeMapper)) and runs it on MESH ARRAY.
#   cmake -DBUILD=<this build> -DSOURCE=<Testing/Consumer> -DMESH=... -DARRAY=... -P BuildAndRun.cmake
set(work "${BUILD}/consumer")
file(REMOVE_RECURSE "${work}")
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "consumer: ${what} failed (${status}):\n${out}")
  endif()
  message(STATUS "consumer: ${what}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()
run("install" ${CMAKE_COMMAND} --install "${BUILD}" --prefix "${work}/install")
run("configure" ${CMAKE_COMMAND} -S "${SOURCE}" -B "${work}/build" -G Ninja
  -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${work}/install")
run("build" ${CMAKE_COMMAND} --build "${work}/build")
run("myapp" "${work}/build/myapp" "${MESH}" "${ARRAY}")
message(STATUS "${last_output}")
