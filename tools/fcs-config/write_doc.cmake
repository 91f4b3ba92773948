# cmake -DFCS_CONFIG=<fcs-config> -DOUT=<docs/CONFIG.md> -P write_doc.cmake: writes the schema's Markdown.
execute_process(COMMAND ${FCS_CONFIG} schema OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FCS_CONFIG} schema failed (${rc})")
endif()
