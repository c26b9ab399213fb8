# cmake -DINPUT=<file.spv> -DOUTPUT=<file.spv.inc> -P embed_spirv.cmake
#
# Writes the SPIR-V words of INPUT as a comma-separated list of C++ literals,
# to be #included inside an array initializer. SPIR-V is a stream of 32-bit
# words in the producer's byte order; glslangValidator writes host order, and
# the magic number check below rejects a file in the other order.
file(READ ${INPUT} hex HEX)
string(LENGTH "${hex}" length)
math(EXPR remainder "${length} % 8")
if(length EQUAL 0 OR NOT remainder EQUAL 0)
  message(FATAL_ERROR "${INPUT}: not a SPIR-V module (${length} hex digits)")
endif()
if(NOT hex MATCHES "^03022307")
  message(FATAL_ERROR "${INPUT}: not a little-endian SPIR-V module (bad magic number)")
endif()
# Eight words a line; each word's bytes are reversed from file order.
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1u," words "${hex}")
string(REGEX REPLACE "((0x[0-9a-f]+u,){8})" "\\1\n" words "${words}")
file(WRITE ${OUTPUT}.tmp "${words}\n")
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
