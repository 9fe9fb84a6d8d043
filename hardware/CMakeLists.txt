# Hardware backends: MEGA-DCS (libdc1394), UVC stereo (OpenCV), TrackerPod (libusb), PTU-D46
# (serial). libdc1394 and libusb stay private: no public header includes them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(DC1394 REQUIRED IMPORTED_TARGET libdc1394-2)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
find_package(yaml-cpp REQUIRED)

file(GLOB HEED_HARDWARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(heed_hardware ${HEED_HARDWARE_SOURCES})
# In a unity build (HEED_UNITY_BUILD) these two compile alone: their Impl holds a type of the
# file's anonymous namespace, which gcc warns about (-Wsubobject-linkage) once it is included.
set_source_files_properties(src/megadcs_camera.cc src/uvc_stereo_camera.cc
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(heed_hardware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(heed_hardware
  PUBLIC heed_tracker opencv_core opencv_imgproc opencv_calib3d
  PRIVATE opencv_videoio PkgConfig::DC1394 PkgConfig::LIBUSB)
# heed calibrate reads chessboard images and writes its report's PNGs.
target_link_libraries(heed_hardware PRIVATE opencv_imgcodecs)
target_link_libraries(heed_hardware PUBLIC heed_common)
# Stereo calibration files are read with yaml-cpp and tinyxml2, not cv::FileStorage.
target_link_libraries(heed_hardware PRIVATE yaml-cpp PkgConfig::TINYXML2)
