# fcs-bridge: the Foxglove WebSocket server and the dashboard page (docs/BRIDGE.md).
#   fcs_bridge   the protocol side (channels, subscriptions, bounded outboxes, fault commands and
#                parameter requests from JSON), no sockets and no DDS: unit-tested in tests/bridge
#   fcs-bridge   that library on websocketpp + standalone asio (server.cpp) and one DDS participant
#                (bus.cpp)
# websocketpp (header-only, on standalone asio) and nlohmann-json are Debian packages
# (deploy/install-deps.sh); without them the bridge is not built.
find_package(websocketpp CONFIG QUIET)
find_package(nlohmann_json 3.2 CONFIG QUIET)
find_path(FCS_ASIO_INCLUDE_DIR asio.hpp)
if(NOT websocketpp_FOUND OR NOT nlohmann_json_FOUND OR NOT FCS_ASIO_INCLUDE_DIR)
  message(WARNING "fcs-bridge not built: needs libwebsocketpp-dev, libasio-dev and nlohmann-json3-dev (deploy/install-deps.sh)")
  return()
endif()

add_library(fcs_bridge STATIC src/core.cpp src/fault_json.cpp src/parameter_json.cpp src/protocol.cpp
                              src/samples.cpp src/static_files.cpp)
target_include_directories(fcs_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fcs_bridge
  PUBLIC fcs_recording fcs_fault_args fcs_core fcs_node fcs_config nlohmann_json::nlohmann_json
  PRIVATE fcs_dds yaml-cpp fcs_warnings)

add_executable(fcs-bridge main.cpp server.cpp bus.cpp)
# websocketpp on standalone asio, C++11 STL (no Boost).
target_compile_definitions(fcs-bridge PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_
  FCS_DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/config/scenarios/paper-deadzone.yaml"
  FCS_DEFAULT_WEB_ROOT="${PROJECT_SOURCE_DIR}/web/dashboard")
target_include_directories(fcs-bridge SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR} ${FCS_ASIO_INCLUDE_DIR})
target_link_libraries(fcs-bridge PRIVATE fcs_bridge fcs_recording fcs_dds fcs_config CLI11::CLI11 fcs_cli fcs_warnings)
