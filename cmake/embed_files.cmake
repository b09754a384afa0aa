# clusterlight_embed(TARGET name NAMESPACE ns FUNCTION fn BASE dir FILES f...)
# Generates a C++ source that holds the files' text, so the executable needs no file outside
# itself at run time (shaders, the default scene). The table is regenerated when a file changes.
set(_CLUSTERLIGHT_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/embed_generate.cmake)

function(clusterlight_embed)
  cmake_parse_arguments(E "" "TARGET;NAMESPACE;FUNCTION;BASE" "FILES" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${E_FUNCTION}.cpp)
  set(rel)
  foreach(f IN LISTS E_FILES)
    file(RELATIVE_PATH r ${E_BASE} ${f})
    list(APPEND rel ${r})
  endforeach()
  string(REPLACE ";" "|" rel_arg "${rel}")
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DBASE=${E_BASE} -DFILES=${rel_arg}
            -DNAMESPACE=${E_NAMESPACE} -DFUNCTION=${E_FUNCTION} -P ${_CLUSTERLIGHT_EMBED_SCRIPT}
    DEPENDS ${E_FILES} ${_CLUSTERLIGHT_EMBED_SCRIPT}
    COMMENT "Embedding ${E_FUNCTION}"
    VERBATIM)
  target_sources(${E_TARGET} PRIVATE ${out})
endfunction()
