# fcs_recording: the FCS bus as the recording tools see it (the bus table's topics, the replay plan,
# idl/fcs.idl built in as the MCAP schema text); the raw endpoints are the DDS runtime's
# (fcs/dds/raw.hpp). Used by fcs-record, fcs-replay, fcs-export, fcs-bridge.
add_library(fcs_recording STATIC src/topics.cpp src/replay.cpp)
target_include_directories(fcs_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fcs_recording PUBLIC fcs_dds fcs_wire fcs_mcap PRIVATE fcs_warnings)

# fcs_manifest: the run manifest that makes a recording self-contained (fcs/recording/manifest.hpp):
# written by fcs-record, read by fcs-export and fcs-refly. No DDS.
# The code version is taken when the build is configured: `git describe --always --dirty`, or the
# project version outside a git checkout.
set(FCS_CODE_VERSION ${PROJECT_VERSION})
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    OUTPUT_VARIABLE fcs_git_describe RESULT_VARIABLE fcs_git_rc
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(fcs_git_rc EQUAL 0 AND fcs_git_describe)
    set(FCS_CODE_VERSION ${fcs_git_describe})
  endif()
endif()
add_library(fcs_manifest STATIC src/manifest.cpp)
target_include_directories(fcs_manifest PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(fcs_manifest PRIVATE FCS_CODE_VERSION="${FCS_CODE_VERSION}")
target_link_libraries(fcs_manifest PUBLIC fcs_mcap fcs_config PRIVATE fcs_warnings)
