# tests/security: DDS-Security (deploy/security/, fcs/dds/security.hpp). Label `security`; DDS
# domains 180-199. The keystores are made once per ctest run by the fixture security_keystores.
set(FCS_SECURITY_MAKE_KEYSTORE ${PROJECT_SOURCE_DIR}/deploy/security/make-keystore.sh)
set(FCS_SECURITY_KEYSTORES ${CMAKE_CURRENT_BINARY_DIR}/keystores)

# The layout, the CAs, the signatures and the grants of a fresh keystore, with openssl.
add_test(NAME security.keystore
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_keystore.sh ${FCS_SECURITY_MAKE_KEYSTORE} $<TARGET_FILE:fcs-config>)
set_tests_properties(security.keystore PROPERTIES LABELS security TIMEOUT 120)

add_test(NAME security.make_test_keystores
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_test_keystores.sh ${FCS_SECURITY_MAKE_KEYSTORE}
          $<TARGET_FILE:fcs-config> ${FCS_SECURITY_KEYSTORES})
set_tests_properties(security.make_test_keystores PROPERTIES
  FIXTURES_SETUP security_keystores LABELS security TIMEOUT 120)

function(fcs_security_gtest target source)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE fcs_dds GTest::gtest_main fcs_warnings)
  target_compile_definitions(${target} PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               FCS_TEST_KEYSTORES="${FCS_SECURITY_KEYSTORES}")
  gtest_discover_tests(${target} TEST_PREFIX security. DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS security FIXTURES_REQUIRED security_keystores TIMEOUT 60 ${ARGN})
endfunction()

fcs_security_gtest(fcs_security_test_check_enclave test_check_enclave.cpp)
# Participants on loopback UDP: one test at a time, each on its own domain.
fcs_security_gtest(fcs_security_test_secure_bus test_secure_bus.cpp RUN_SERIAL TRUE)

# The protection kinds on the wire (tcpdump on loopback; skipped without root or tcpdump).
add_test(NAME security.wire
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_wire.sh $<TARGET_FILE:fcs_security_test_secure_bus>)
set_tests_properties(security.wire PROPERTIES
  FIXTURES_REQUIRED security_keystores LABELS security TIMEOUT 120 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)

# The five services secured (deploy/launch.sh --secure), domains 186-189.
set(FCS_SECURITY_RUN_ENV "FCS_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "FCS_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
function(fcs_security_run_test name timeout_s script)
  add_test(NAME security.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(security.${name} PROPERTIES
    FIXTURES_REQUIRED security_keystores LABELS "security;integration" TIMEOUT ${timeout_s} RUN_SERIAL TRUE
    ENVIRONMENT "${FCS_SECURITY_RUN_ENV}" SKIP_RETURN_CODE 77)
endfunction()
fcs_security_run_test(lockstep_run  180  test_secure_lockstep.sh  ${FCS_SECURITY_KEYSTORES}/keystore 186)
fcs_security_run_test(access        120  test_secure_access.sh    ${FCS_SECURITY_KEYSTORES} 187)
fcs_security_run_test(run_wire      120  test_secure_run_wire.sh  ${FCS_SECURITY_KEYSTORES}/keystore 188)
fcs_security_run_test(lockstep_fdir 180  test_secure_lockstep.sh  ${FCS_SECURITY_KEYSTORES}/keystore 189
                      fault-stuck-left-elevon-wls-detected)

# Identity bound to role (domains 190-199): a forger of statuses, then the runs it attacks.
add_executable(fcs_security_forge_status forge_status.cpp)
target_link_libraries(fcs_security_forge_status PRIVATE fcs_dds fcs_warnings)
target_compile_definitions(fcs_security_forge_status PRIVATE FCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fcs_security_run_test(forgery       180  test_secure_forgery.sh   $<TARGET_FILE:fcs_security_forge_status>
                      ${FCS_SECURITY_KEYSTORES}/keystore 191)
fcs_security_run_test(isolation     180  test_secure_isolation.sh $<TARGET_FILE:fcs_security_forge_status>
                      ${FCS_SECURITY_KEYSTORES} 192)
fcs_security_run_test(snapshot      240  test_secure_snapshot.sh  $<TARGET_FILE:fcs_security_forge_status>
                      ${FCS_SECURITY_KEYSTORES} 193)
