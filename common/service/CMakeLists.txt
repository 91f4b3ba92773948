# fcs_service: the process around a node (services/<name>/main.cpp adds only the wiring): command
# line, config, logging, signals, lifecycle and fcs/service_status, the other services' statuses,
# the node's ports wired to the bus table's endpoints.
add_library(fcs_service STATIC
  src/peer_watch.cpp
  src/service.cpp
  src/service_main.cpp
  src/status.cpp
)
target_include_directories(fcs_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fcs_service
  PUBLIC fcs_dds fcs_node fcs_loop fcs_config spdlog::spdlog
  PRIVATE CLI11::CLI11 fcs_warnings)
