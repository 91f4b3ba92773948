# The per-topic layer from a changed IDL: fcs-idlgen and fastddsgen on a copy of idl/fcs.idl with one
# more field, what they generate compiled and tested (not a rebuild of the tree).
if(TARGET fcs_dds)
  add_test(NAME idlgen.extra_field
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_extra_field.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:fcs-idlgen>
            ${CMAKE_CXX_COMPILER}
            "${PROJECT_SOURCE_DIR}/common/bus/include;${PROJECT_SOURCE_DIR}/common/node/include;${PROJECT_SOURCE_DIR}/common/wire/include"
            "$<TARGET_FILE:fcs_wire>;$<TARGET_FILE:fcs_units>;$<TARGET_FILE:fcs_bus_table>"
            "${FCS_SANITIZER_FLAGS}")
  set_tests_properties(idlgen.extra_field PROPERTIES LABELS "unit" TIMEOUT 300)
endif()
