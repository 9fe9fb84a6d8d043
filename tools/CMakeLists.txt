# The heed command line: wiring only. Each subcommand declares its options and calls a library
# function (the application is heed_app in app/, tested there without a process); no file here
# builds a world, scores, or loops over frames.
find_package(CLI11 REQUIRED)

# The live view: the panel and its wire format (no highgui, no OSMesa), and heed-view, the one
# binary that opens a window (highgui pulls in libGL, which must never meet OSMesa; docs/notes.md).
add_library(heed_view view/src/overlay.cc view/src/panel.cc view/src/stream.cc)
target_include_directories(heed_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/view/include)
find_package(Threads REQUIRED)
target_link_libraries(heed_view PUBLIC heed_tracker opencv_core opencv_imgproc PRIVATE Threads::Threads)
if(TARGET opencv_highgui)
  add_executable(heed-view view/heed_view_main.cc)
  target_link_libraries(heed-view PRIVATE heed_view opencv_highgui CLI11::CLI11)
else()
  message(STATUS "heed: OpenCV highgui not found, heed-view (the live view window) is not built")
endif()

# One file per subcommand (or a few related ones); main.cc registers each with one line.
file(GLOB HEED_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/heed/*.cc)
add_executable(heed ${HEED_COMMAND_SOURCES})
target_link_libraries(heed PRIVATE heed_app CLI11::CLI11)
target_compile_definitions(heed PRIVATE HEED_VERSION="${PROJECT_VERSION}"
                                        HEED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
