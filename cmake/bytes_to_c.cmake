# cmake -DIN=FILE -DOUT=FILE.cpp -DNAME=ident -P cmake/bytes_to_c.cmake
# Any file as `alignas(8) const unsigned char NAME[]` and `NAME_len` (for
# images `imb blob to-c` refuses: a signed blob, a key file).
file(READ ${IN} hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR byte_count "${hex_length} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," body "${hex}")
file(WRITE ${OUT} "// Generated from ${IN} by cmake/bytes_to_c.cmake. Do not edit.\nextern const unsigned char ${NAME}[];\nextern const unsigned int ${NAME}_len;\nalignas(8) const unsigned char ${NAME}[] = {${body}};\nconst unsigned int ${NAME}_len = ${byte_count};\n")
