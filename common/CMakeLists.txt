# Header-only helpers every module may use: the checked numeric conversion of all parsers, and
# the escaping of text put in an HTML page (the run reports and the calibration report).
add_library(heed_common INTERFACE)
target_include_directories(heed_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
