# cmake -DFCS_CONFIG=<fcs-config> [-DWHAT=schema|bus] -DOUT=<file> -P write_doc.cmake: writes fcs-config WHAT's Markdown.
if(NOT DEFINED WHAT)
  set(WHAT schema)
endif()
execute_process(COMMAND ${FCS_CONFIG} ${WHAT} OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FCS_CONFIG} schema failed (${rc})")
endif()
