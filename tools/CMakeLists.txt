# The heed command line. Wiring only: adapters and sinks are chosen here; no algorithm lives in
# tools/. heed_cli_lib holds the subcommands so tests can call them without a process.
find_package(CLI11 REQUIRED)

file(GLOB HEED_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/src/*.cc)
add_library(heed_cli_lib ${HEED_CLI_SOURCES})
target_include_directories(heed_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib/include)
target_link_libraries(heed_cli_lib PUBLIC heed_tracker heed_io heed_scenes heed_scoring heed_sim
                                           opencv_imgcodecs opencv_objdetect opencv_videoio)
if(TARGET heed_hardware)
  target_link_libraries(heed_cli_lib PUBLIC heed_hardware)
  target_compile_definitions(heed_cli_lib PUBLIC HEED_HAVE_HARDWARE)
endif()

add_executable(heed heed/main.cc)
target_link_libraries(heed PRIVATE heed_cli_lib CLI11::CLI11)
target_compile_definitions(heed PRIVATE HEED_VERSION="${PROJECT_VERSION}"
                                        HEED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
