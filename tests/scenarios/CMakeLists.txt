# Every scenario in scenes/ runs closed-loop as a CTest test: it passes when `heed run` exits 0,
# i.e. when every expectation in the file holds (exit 1: an expectation failed, 2: bad input).
file(GLOB scenarios CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.yaml)
foreach(scenario ${scenarios})
  get_filename_component(name ${scenario} NAME_WE)
  add_test(NAME scenario.${name}
           COMMAND heed run ${scenario} --out ${CMAKE_BINARY_DIR}/scenario-out/${name} --quiet)
  set_tests_properties(scenario.${name} PROPERTIES TIMEOUT 600 LABELS scenario
                       ENVIRONMENT "LP_NUM_THREADS=0;MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-cache")
endforeach()
