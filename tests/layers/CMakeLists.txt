# deploy/check-layers.py (run by deploy/check-style.sh too): the layers of docs/ARCHITECTURE.md hold,
# and the check catches an include that runs up one.
add_test(NAME layers.check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_check_layers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layers.check PROPERTIES LABELS "unit;style" TIMEOUT 60)
