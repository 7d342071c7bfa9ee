# sq_oracle: what judges the core and feeds its benchmarks, kept out of the shipped core library:
# the double-precision reference renderers (ReferenceRenderer.h: the test oracle, and the
# exact reference sq-bench measures error against) and the core-mesh file format (.sqmesh,
# CoreMeshFile.h: sq-render --export-core-mesh writes it, sq-core-bench and the fuzzer read
# it). Linked by the tests, the fuzzer and the tools in Apps/.
add_library(sq_oracle STATIC CoreMeshFile.cxx ReferenceRenderer.cxx)
set_target_properties(sq_oracle PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(sq_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sq_oracle PUBLIC sq_core)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(sq_oracle PRIVATE -Wall -Wextra)
endif()
