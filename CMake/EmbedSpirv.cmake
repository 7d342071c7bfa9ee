# cmake -DINPUT=shader.spv -DOUTPUT=shader.h -DSYMBOL=name -P EmbedSpirv.cmake
# Writes the SPIR-V binary INPUT as a C header holding `const uint32_t SYMBOL[]` (its words in
# the file's little-endian order), as glslangValidator --vn would.
file(READ "${INPUT}" bytes HEX)
string(LENGTH "${bytes}" length)
math(EXPR remainder "${length} % 8")
if(length EQUAL 0 OR NOT remainder EQUAL 0)
  message(FATAL_ERROR "${INPUT} is not SPIR-V: ${length} hex digits, not whole 32-bit words")
endif()
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1," words "${bytes}")
# Eight words to a line.
string(REGEX REPLACE "((0x........,){8})" "\\1\n" words "${words}")
file(WRITE "${OUTPUT}" "// Generated from ${INPUT} by CMake/EmbedSpirv.cmake.\n#pragma once\n#include <cstdint>\n"
  "const uint32_t ${SYMBOL}[] = {\n${words}\n};\n")
