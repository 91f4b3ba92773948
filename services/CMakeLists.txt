# services/: the FCS processes (five in every run, fcs-fdir when the scenario names an fdir preset).
# Each is a thin adapter over its node (common/node), built on the service skeleton (common/service).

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
