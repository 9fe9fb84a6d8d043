# Header-only helpers every module may use: the checked numeric conversion of all parsers.
add_library(heed_common INTERFACE)
target_include_directories(heed_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
