# fcs-campaign (docs/CAMPAIGNS.md): a thin CLI over fcs_campaign. Its plot script is copied next to
# the binary, where fcs-campaign runs it from.
add_executable(fcs-campaign main.cpp)
target_link_libraries(fcs-campaign PRIVATE fcs_campaign fcs_config CLI11::CLI11 fcs_cli fcs_warnings)
configure_file(fcs-campaign-plot ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/fcs-campaign-plot COPYONLY)
