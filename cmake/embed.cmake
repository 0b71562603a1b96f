# umbra_embed_files(OUTPUT file.cpp FUNCTION name FILES a b ...): generates a C++ source that
# defines `std::span<const umbra::embedded::File> umbra::embedded::<FUNCTION>()` (see
# host/base/embedded.h) with the name and text of every file, regenerated when one changes.
set(UMBRA_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/embed_files.cmake)

function(umbra_embed_files)
  cmake_parse_arguments(EMBED "" "OUTPUT;FUNCTION" "FILES" ${ARGN})
  string(REPLACE ";" "|" files "${EMBED_FILES}")
  add_custom_command(
    OUTPUT ${EMBED_OUTPUT}
    COMMAND ${CMAKE_COMMAND} -DFILES=${files} -DOUTPUT=${EMBED_OUTPUT}
            -DFUNCTION=${EMBED_FUNCTION} -P ${UMBRA_EMBED_SCRIPT}
    DEPENDS ${EMBED_FILES} ${UMBRA_EMBED_SCRIPT}
    COMMENT "Embedding ${EMBED_FUNCTION}"
    VERBATIM)
endfunction()
