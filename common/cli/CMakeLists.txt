# fcs_cli: the one way every tool reads its command line (bad arguments: one line, exit 2).
add_library(fcs_cli INTERFACE)
target_include_directories(fcs_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fcs_cli INTERFACE CLI11::CLI11)
