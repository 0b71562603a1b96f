# umbra_embed_text(OUTPUT file.cpp SYMBOL name INPUT file): generates a C++ source that
# defines `extern const char umbra::embedded::<SYMBOL>[]` with the text of INPUT, regenerated
# whenever INPUT changes.
set(UMBRA_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/embed_text.cmake)

function(umbra_embed_text)
  cmake_parse_arguments(EMBED "" "OUTPUT;SYMBOL;INPUT" "" ${ARGN})
  add_custom_command(
    OUTPUT ${EMBED_OUTPUT}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${EMBED_INPUT} -DOUTPUT=${EMBED_OUTPUT}
            -DSYMBOL=${EMBED_SYMBOL} -P ${UMBRA_EMBED_SCRIPT}
    DEPENDS ${EMBED_INPUT} ${UMBRA_EMBED_SCRIPT}
    COMMENT "Embedding ${EMBED_INPUT}"
    VERBATIM)
endfunction()
