# Every scenario in scenes/ runs closed-loop as a CTest test: it passes when `heed run` exits 0,
# i.e. when every expectation in the file holds (exit 1: an expectation failed, 2: bad input).
# COST (duration_s times the number of seeds, about proportional to the run's time) lets
# `ctest -j` start the longest scenarios first, so the short unit tests fill the gaps instead
# of a long scenario running alone at the end (a clean CI clone has no timings of earlier runs).
file(GLOB scenarios CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.yaml)
foreach(scenario ${scenarios})
  get_filename_component(name ${scenario} NAME_WE)
  file(STRINGS ${scenario} duration_line REGEX "^duration_s: *[0-9.]+" LIMIT_COUNT 1)
  file(STRINGS ${scenario} seeds_line REGEX "^seeds: *\\[" LIMIT_COUNT 1)
  string(REGEX REPLACE "^duration_s: *([0-9]+).*" "\\1" duration "${duration_line}")
  if(NOT duration MATCHES "^[0-9]+$")
    set(duration 10)
  endif()
  string(REGEX MATCHALL "[0-9]+" seeds "${seeds_line}")
  list(LENGTH seeds n_seeds)
  if(n_seeds EQUAL 0)
    set(n_seeds 1)
  endif()
  math(EXPR cost "${duration} * ${n_seeds}")
  # --threads 1: `ctest -j` already fills the cores, and a second render thread per run only
  # adds its copy of the draws (about 7 % more CPU a run); the outputs are the same bytes.
  add_test(NAME scenario.${name}
           COMMAND heed run ${scenario} --out ${CMAKE_BINARY_DIR}/scenario-out/${name} --quiet
                   --threads 1)
  set_tests_properties(scenario.${name} PROPERTIES TIMEOUT 600 LABELS scenario COST ${cost}
                       ENVIRONMENT "LP_NUM_THREADS=0;MESA_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/mesa-cache")
endforeach()
