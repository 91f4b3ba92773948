# fcs_dictionary.json beside the binaries, rewritten whenever the IDL, the bus table or the schema
# change (it is built from fcs-dictionary, which links them).
find_package(nlohmann_json 3.2 CONFIG REQUIRED)
add_executable(fcs-dictionary main.cpp)
target_link_libraries(fcs-dictionary PRIVATE fcs_wire fcs_config fcs_core nlohmann_json::nlohmann_json CLI11::CLI11 fcs_cli
                                             fcs_warnings)
set(FCS_DICTIONARY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/fcs_dictionary.json)
add_custom_command(OUTPUT ${FCS_DICTIONARY}
  COMMAND fcs-dictionary --out ${FCS_DICTIONARY}
  DEPENDS fcs-dictionary
  COMMENT "Writing fcs_dictionary.json"
  VERBATIM)
add_custom_target(fcs-dictionary-json ALL DEPENDS ${FCS_DICTIONARY})
install(FILES ${FCS_DICTIONARY} DESTINATION bin COMPONENT runtime)
