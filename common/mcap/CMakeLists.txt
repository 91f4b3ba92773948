# fcs_mcap: our MCAP writer and reader (https://mcap.dev/spec), chunk compression with Debian's
# libzstd and liblz4. Used by fcs-record, fcs-replay and fcs-export.

find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(fcs_mcap STATIC
  src/format.cpp
  src/compression.cpp
  src/writer.cpp
  src/reader.cpp
)
target_include_directories(fcs_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fcs_mcap PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 fcs_warnings)
set_target_properties(fcs_mcap PROPERTIES POSITION_INDEPENDENT_CODE ON)
