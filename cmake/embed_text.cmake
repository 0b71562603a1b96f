# Script mode half of embed.cmake: writes INPUT's bytes as a char array (hex, so that any
# text survives, whatever quotes or delimiters it holds).
file(READ ${INPUT} content HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${content}")
file(WRITE ${OUTPUT}
  "// Generated from ${INPUT} by cmake/embed_text.cmake; do not edit.\n"
  "namespace umbra::embedded {\n"
  "extern const char ${SYMBOL}[];\n"
  "const char ${SYMBOL}[] = {${bytes} '\\0'};\n"
  "}\n")
