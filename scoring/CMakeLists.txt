# Tracking (CLEAR MOT, IDF1, HOTA) and interest metrics. Reads ground truth and tracker outputs
# as plain data; knows neither the simulator nor the tracker's internals.
file(GLOB HEED_SCORING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
if(HEED_SCORING_SOURCES)
  add_library(heed_scoring ${HEED_SCORING_SOURCES})
  target_include_directories(heed_scoring PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(heed_scoring PUBLIC heed_common Eigen3::Eigen nlohmann_json::nlohmann_json)
endif()
