# Every test runs through ctest. Unit tests mirror common/; integration tests start processes.
include(GoogleTest)
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(mcap)
add_subdirectory(recording)
add_subdirectory(services)
add_subdirectory(bridge)
