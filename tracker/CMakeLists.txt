# The seed's tracker. Depends on OpenCV and Eigen only: nothing of the simulator, the hardware,
# OpenGL, assimp, libusb or libdc1394 may appear here (tests/tracker/boundary_test checks).
# heed_common is the project's own header-only checked numeric conversion (standard library only;
# the boundary test checks that too).
file(GLOB HEED_TRACKER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(heed_tracker ${HEED_TRACKER_SOURCES})
target_include_directories(heed_tracker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(heed_tracker PUBLIC opencv_core opencv_imgproc opencv_calib3d
                                          opencv_objdetect opencv_dnn Eigen3::Eigen)
target_link_libraries(heed_tracker PRIVATE heed_common)
target_include_directories(heed_tracker SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# The BlazeFace model (blazeface_faces) is shipped in tracker/models and found there.
target_compile_definitions(heed_tracker PRIVATE
                           HEED_TRACKER_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models")
