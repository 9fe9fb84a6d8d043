# Session folders (recordings and sequences), per-frame JSON and MOTChallenge text.
file(GLOB HEED_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
if(HEED_IO_SOURCES)
  add_library(heed_io ${HEED_IO_SOURCES})
  target_include_directories(heed_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(heed_io PUBLIC heed_tracker opencv_imgcodecs nlohmann_json::nlohmann_json)
  target_link_libraries(heed_io PUBLIC heed_common)
endif()
