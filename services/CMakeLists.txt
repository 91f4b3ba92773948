# services/: the FCS processes (five in every run, fcs-fdir when the scenario names an fdir preset). Each is a thin adapter over common/ built on one skeleton
# (services/skeleton): participant + QoS, validated typed readers/writers, status, signals, CLI.

find_package(fastrtps REQUIRED)
find_package(OpenSSL 3 REQUIRED)  # libcrypto: the DDS-Security enclave checks (skeleton/src/security.cpp)

add_library(fcs_service STATIC
  skeleton/src/bus.cpp
  skeleton/src/event_queue.cpp
  skeleton/src/fastdds_log.cpp
  skeleton/src/participant.cpp
  skeleton/src/peer_watch.cpp
  skeleton/src/raw.cpp
  skeleton/src/security.cpp
  skeleton/src/service.cpp
  skeleton/src/service_main.cpp
  skeleton/src/topics.cpp
  skeleton/src/translate.cpp
  skeleton/src/validation.cpp
)
target_include_directories(fcs_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/skeleton/include)
target_link_libraries(fcs_service
  PUBLIC fcs_idl fcs_core fcs_config fastrtps spdlog::spdlog
  PRIVATE CLI11::CLI11 OpenSSL::Crypto fcs_warnings)

function(fcs_service_executable target source)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE fcs_service fcs_warnings ${ARGN})
endfunction()

fcs_service_executable(fcs-plant plant/main.cpp fcs_io)
fcs_service_executable(fcs-guidance guidance/main.cpp)
fcs_service_executable(fcs-controller controller/main.cpp)
fcs_service_executable(fcs-allocator allocator/main.cpp)
fcs_service_executable(fcs-actuator-bank actuator_bank/main.cpp)
fcs_service_executable(fcs-fdir fdir/main.cpp)
