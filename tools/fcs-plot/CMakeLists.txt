# fcs-plot (Python, Debian's matplotlib/numpy): its tests run through ctest.
add_test(NAME fcs_plot_tests
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_fcs_plot.py)
set_tests_properties(fcs_plot_tests PROPERTIES LABELS tools TIMEOUT 300)
