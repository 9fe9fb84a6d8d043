# Scenario files (scenes/*.yaml) and the library that reads them and evaluates people's scripts.
find_package(yaml-cpp REQUIRED)
add_library(heed_scenes src/scenario.cc)
target_include_directories(heed_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(heed_scenes PUBLIC heed_tracker PRIVATE yaml-cpp heed_scoring)
target_link_libraries(heed_scenes PUBLIC heed_common)
