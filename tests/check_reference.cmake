# A committed reference page must equal what `tactigrasp schema PAGE` generates from the
# schema, so the documented keys, units and defaults cannot drift from the code.
# -DCLI=tactigrasp -DPAGE=name -DDOC=docs/reference/name.md -DOUT=generated copy
execute_process(COMMAND ${CLI} schema ${PAGE} OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "tactigrasp schema ${PAGE} failed (exit ${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${DOC} ${OUT} RESULT_VARIABLE differs)
if(differs)
  message(FATAL_ERROR "${DOC} differs from `tactigrasp schema ${PAGE}` (${OUT}); regenerate it with "
                      "build/bin/tactigrasp schema ${PAGE} > docs/reference/${PAGE}.md")
endif()
