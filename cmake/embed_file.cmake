# cmake -DIN=<file> -DOUT=<cpp> -DNAME=<symbol> -P embed_file.cmake
# Writes a C++ source defining `extern const char* const NAME` (NUL-terminated) and `NAME_size`.
file(READ "${IN}" hex HEX)
string(LENGTH "${hex}" n)
math(EXPR bytes "${n} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," body "${hex}")
string(REGEX REPLACE "(0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,)" "\\1\n" body "${body}")
file(WRITE "${OUT}" "// Generated from ${IN} by cmake/embed_file.cmake. Do not edit.\n#include <cstddef>\nstatic const unsigned char ${NAME}_bytes[] = {\n${body}0x00};\nextern const char* const ${NAME};\nextern const std::size_t ${NAME}_size;\nconst char* const ${NAME} = reinterpret_cast<const char*>(${NAME}_bytes);\nconst std::size_t ${NAME}_size = ${bytes};\n")
