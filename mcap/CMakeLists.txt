# MCAP files for Foxglove and the ROS tools: the format (writer.h, from the public specification)
# and heed's content in it (run_writer.h). zstd and zlib (CRC-32) from Debian; base64 from OpenSSL.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HEED_ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(heed_mcap src/writer.cc src/run_writer.cc src/foxglove_schemas.cc src/export_session.cc)
target_include_directories(heed_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(heed_mcap PUBLIC heed_tracker heed_io nlohmann_json::nlohmann_json
                                PRIVATE PkgConfig::HEED_ZSTD ZLIB::ZLIB OpenSSL::Crypto
                                        opencv_imgcodecs)

# The loop's sink (mcap_sink.h): `heed run/replay/live --mcap FILE`. Apart from heed_mcap so
# that the file format does not depend on the loop.
add_library(heed_mcap_sink src/mcap_sink.cc)
target_link_libraries(heed_mcap_sink PUBLIC heed_mcap heed_loop)
